// The MPC step: rotate into the frame towards the target, plan (intercept or
// synchronised), sample the setpoints ahead, convert to attitude.
#include "autonomy/planning/mpc.hpp"

#include <algorithm>
#include <cmath>

namespace autonomy::planning {
namespace {

using firmware_bridge::params::ParameterNode;

struct Rotation {
  double c, s;  // cos, sin of alpha
  // World -> frame rotated by alpha.
  std::array<double, 3> in(const std::array<double, 3>& w) const {
    return {c * w[0] + s * w[1], -s * w[0] + c * w[1], w[2]};
  }
  // Frame -> world.
  std::array<double, 3> out(const std::array<double, 3>& f) const {
    return {c * f[0] - s * f[1], s * f[0] + c * f[1], f[2]};
  }
};

}  // namespace

double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * M_PI);
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

MpcParameters MpcParameters::load(const ParameterNode& root) {
  MpcParameters p;
  const ParameterNode mpc = root.child("mpc");
  p.period_s = mpc.number("period_s");
  p.dt_setp_xy_s = mpc.number("dt_setp_xy_s");
  p.dt_setp_z_s = mpc.number("dt_setp_z_s");
  p.gravity_m_s2 = mpc.number("gravity_m_s2");
  p.yaw_gain_1_s = mpc.number("yaw_gain_1_s");
  p.yaw_rate_max_rad_s = mpc.number("yaw_rate_max_rad_s");
  p.alpha_min_distance_m = mpc.number("alpha_min_distance_m");
  const ParameterNode lim = root.child("limits");
  p.a_max_xy_m_s2 = lim.number("a_max_xy_m_s2", 1e-6, 1e6);
  p.a_max_z_m_s2 = lim.number("a_max_z_m_s2", 1e-6, 1e6);
  p.j_max_xy_m_s3 = lim.number("j_max_xy_m_s3", 1e-6, 1e6);
  p.j_max_z_m_s3 = lim.number("j_max_z_m_s3", 1e-6, 1e6);
  const ParameterNode modes = root.child("modes");
  const char* names[3] = {"normal", "exploration", "picking"};
  for (int i = 0; i < 3; ++i) {
    const ParameterNode m = modes.child(names[i]);
    p.modes[i].v_max_xy_m_s = m.number("v_max_xy_m_s", 1e-6, 1e6);
    p.modes[i].v_max_z_m_s = m.number("v_max_z_m_s", 1e-6, 1e6);
  }
  return p;
}

MpcParameters MpcParameters::load_file(const std::filesystem::path& path) {
  return load(ParameterNode::load_file(path));
}

Limits3 MpcParameters::limits(OperationMode mode) const {
  const ModeLimits& m = modes[static_cast<int>(mode)];
  Limits3 l;
  l.axis[0] = AxisLimits::symmetric(m.v_max_xy_m_s, a_max_xy_m_s2, j_max_xy_m_s3);
  l.axis[1] = l.axis[0];
  l.axis[2] = AxisLimits::symmetric(m.v_max_z_m_s, a_max_z_m_s2, j_max_z_m_s3);
  return l;
}

AttitudeCommand Mpc::step(const MavState& state, const NavigationTarget& target,
                          OperationMode mode) {
  AttitudeCommand cmd;
  const double dx = target.p_world_m[0] - state.p_world_m[0];
  const double dy = target.p_world_m[1] - state.p_world_m[1];
  // alpha points at the target; close to it the direction is noise, keep it.
  if (!have_alpha_ || std::hypot(dx, dy) >= params_.alpha_min_distance_m) {
    alpha_rad_ = std::atan2(dy, dx);
    have_alpha_ = true;
  }
  const Rotation rot{std::cos(alpha_rad_), std::sin(alpha_rad_)};
  const auto p = rot.in(state.p_world_m);
  const auto v = rot.in(state.v_world_m_s);
  const auto a = rot.in(state.a_world_m_s2);
  const auto pt = rot.in(target.p_world_m);
  const auto vt = rot.in(target.v_world_m_s);
  State3 start;
  for (std::size_t i = 0; i < kAxes; ++i) start.axis[i] = {p[i], v[i], a[i]};
  const Limits3 lim = params_.limits(mode);
  const bool moving = std::abs(vt[0]) + std::abs(vt[1]) + std::abs(vt[2]) > 0.0;
  if (moving) {
    cmd.status = plan_intercept(start, pt, vt, lim, plan_);
    cmd.intercepting = true;
  } else {
    State3 goal;
    for (std::size_t i = 0; i < kAxes; ++i) goal.axis[i] = {pt[i], 0.0, 0.0};
    cmd.status = plan_synchronized(start, goal, lim, plan_);
  }
  // Unsynchronised but valid per-axis plans are still flyable.
  const bool usable = cmd.status.ok() || cmd.status.result == Result::kSyncInfeasible;
  if (usable) {
    // The setpoints are sampled dt_setp ahead (Table 4), but at most half the
    // remaining plan: close to the target a plan shorter than dt_setp would
    // otherwise be sampled after its end, command zero and stall the loop
    // short of the target (0.15 m below it vertically with 0.5 s).
    const double half = 0.5 * plan_.duration;
    const State3 ahead_xy = plan_.state_at(std::min(params_.dt_setp_xy_s, half));
    const State3 ahead_z = plan_.state_at(std::min(params_.dt_setp_z_s, half));
    const auto a_world = rot.out({ahead_xy.axis[0].a, ahead_xy.axis[1].a, 0.0});
    const double cy = std::cos(state.yaw_rad), sy = std::sin(state.yaw_rad);
    const double a_forward = cy * a_world[0] + sy * a_world[1];
    const double a_left = -sy * a_world[0] + cy * a_world[1];
    cmd.pitch_rad = std::atan2(a_forward, params_.gravity_m_s2);
    cmd.roll_rad = std::atan2(a_left, params_.gravity_m_s2);
    cmd.climb_rate_m_s = ahead_z.axis[2].v;
    cmd.time_to_target_s = plan_.duration;
  }
  const double yaw_error = wrap_angle(target.yaw_rad - state.yaw_rad);
  cmd.yaw_rate_rad_s = std::clamp(params_.yaw_gain_1_s * yaw_error, -params_.yaw_rate_max_rad_s,
                                  params_.yaw_rate_max_rad_s);
  return cmd;
}

}  // namespace autonomy::planning
