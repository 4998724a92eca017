#include "autonomy/estimation/target_filter.hpp"

#include <algorithm>
#include <cmath>

namespace autonomy::estimation {

TargetObservation observation_from_relative(double stamp_s, int camera_id,
                                            const Eigen::Vector3d& p_rel_ground_m,
                                            const Eigen::Vector3d& p_world_body_m,
                                            const Eigen::Matrix3d& R_world_ground,
                                            double horizontal_distance_m,
                                            const TargetFilterParams& params) {
  TargetObservation o;
  o.stamp_s = stamp_s;
  o.camera_id = camera_id;
  const Eigen::Vector3d p = p_world_body_m + R_world_ground * p_rel_ground_m;
  o.p_world_m = p.head<2>();
  o.sigma_m = params.sigma_base_m + params.sigma_per_m * horizontal_distance_m;
  return o;
}

void TargetFilter::initialise(const TargetObservation& obs) {
  for (int i = 0; i < 2; ++i) {
    axes_[i].reset(obs.p_world_m[i], obs.sigma_m, params_.initial_velocity_sigma_m_s);
  }
  initialised_ = true;
  turn_rate_rad_s_ = 0;
  have_heading_ = false;
  t_s_ = obs.stamp_s;
  last_update_s_ = obs.stamp_s;
  consecutive_rejections_ = 0;
  ++stats_.initialisations;
}

UpdateResult TargetFilter::update(const TargetObservation& obs) {
  if (!obs.p_world_m.allFinite() || !std::isfinite(obs.stamp_s) || !(obs.sigma_m > 0) ||
      !std::isfinite(obs.sigma_m)) {
    ++stats_.invalid;
    return UpdateResult::kRejectedInvalid;
  }
  if (!initialised_ || timed_out(obs.stamp_s)) {
    initialise(obs);
    return UpdateResult::kInitialised;
  }
  if (obs.stamp_s < t_s_ - params_.max_measurement_age_s) {
    ++stats_.stale;
    return UpdateResult::kRejectedStale;
  }
  if (obs.stamp_s > t_s_) predict(obs.stamp_s - t_s_);
  // An observation from slightly before the filter time (the other camera's
  // frame finished later) is carried forward with the estimated velocity, and
  // its variance grows by what that velocity is uncertain.
  const double lag = t_s_ - obs.stamp_s;
  double z[2], r[2], d2 = 0;
  for (int i = 0; i < 2; ++i) {
    z[i] = obs.p_world_m[i] + lag * axes_[i].velocity_m_s();
    r[i] = obs.sigma_m * obs.sigma_m + lag * lag * axes_[i].velocity_variance();
    const double nu = axes_[i].innovation(z[i]);
    d2 += nu * nu / axes_[i].innovation_variance(r[i]);
  }
  if (d2 > params_.gate_chi2) {
    ++stats_.outliers;
    if (++consecutive_rejections_ >= params_.reinit_after_rejections) {
      initialise(obs);
      return UpdateResult::kInitialised;
    }
    return UpdateResult::kRejectedOutlier;
  }
  for (int i = 0; i < 2; ++i) axes_[i].update(z[i], r[i]);
  update_turn_rate();
  consecutive_rejections_ = 0;
  last_update_s_ = std::max(last_update_s_, obs.stamp_s);
  ++stats_.accepted;
  return UpdateResult::kAccepted;
}

// Constant turn rate w over dt: the velocity turns by w dt, the position moves
// along the arc. The constant-velocity limit for w -> 0.
std::pair<Eigen::Vector2d, Eigen::Vector2d> TargetFilter::mean_ahead(double dt_s) const {
  const Eigen::Vector2d p(axes_[0].position_m(), axes_[1].position_m());
  const Eigen::Vector2d v(axes_[0].velocity_m_s(), axes_[1].velocity_m_s());
  const double dt = std::max(dt_s, 0.0);
  const double a = turn_rate_rad_s_ * dt;
  if (std::abs(a) < 1e-9) return {p + dt * v, v};
  const double s = std::sin(a), c = std::cos(a);
  const Eigen::Matrix2d turn{{c, -s}, {s, c}};
  // Integral of the rotation over the step, divided by dt: [[s, -(1-c)], [1-c, s]] / a.
  const Eigen::Matrix2d arc = Eigen::Matrix2d{{s, -(1 - c)}, {1 - c, s}} / a;
  return {p + dt * arc * v, turn * v};
}

void TargetFilter::predict(double dt_s) {
  if (dt_s <= 0) return;
  const auto [p, v] = mean_ahead(dt_s);
  for (auto& a : axes_) a.predict(dt_s, params_.accel_psd_m2_s3);
  for (int i = 0; i < 2; ++i) axes_[i].set_mean(p[i], v[i]);
  t_s_ += dt_s;
}

// The rate the filtered velocity turns at, smoothed; none while too slow for a
// heading. Taken over a baseline of turn_rate_baseline_s, so the velocity's noise
// (a few hundredths of a radian of heading) does not become a turn.
void TargetFilter::update_turn_rate() {
  if (!params_.constant_turn) return;
  const Eigen::Vector2d v(axes_[0].velocity_m_s(), axes_[1].velocity_m_s());
  if (v.norm() < params_.turn_min_speed_m_s) {
    have_heading_ = false;
    turn_rate_rad_s_ = 0;
    return;
  }
  const double heading = std::atan2(v.y(), v.x());
  if (!have_heading_) {
    have_heading_ = true;
    heading_rad_ = heading;
    heading_stamp_s_ = t_s_;
    return;
  }
  const double dt = t_s_ - heading_stamp_s_;
  if (dt < params_.turn_rate_baseline_s) return;
  const double measured = std::remainder(heading - heading_rad_, 2 * M_PI) / dt;
  const double k = -std::expm1(-dt / params_.turn_rate_time_constant_s);
  turn_rate_rad_s_ += k * (measured - turn_rate_rad_s_);
  turn_rate_rad_s_ = std::clamp(turn_rate_rad_s_, -params_.turn_rate_max_rad_s,
                                params_.turn_rate_max_rad_s);
  heading_rad_ = heading;
  heading_stamp_s_ = t_s_;
}

TargetEstimate TargetFilter::estimate(double t_s) const {
  TargetEstimate e;
  e.stamp_s = t_s;
  if (!initialised_) return e;
  e.valid = !timed_out(t_s);
  const auto [p, v] = mean_ahead(t_s - t_s_);
  for (int i = 0; i < 2; ++i) {
    double pi, vi, pp, vv;
    axes_[i].predicted(t_s - t_s_, params_.accel_psd_m2_s3, pi, vi, pp, vv);
    e.p_world_m[i] = p[i];
    e.v_world_m_s[i] = v[i];
    e.p_sigma_m[i] = std::sqrt(pp);
    e.v_sigma_m_s[i] = std::sqrt(vv);
  }
  return e;
}

TargetEstimate TargetFilter::step(double t_s) {
  if (initialised_ && t_s > t_s_) predict(t_s - t_s_);
  return estimate(t_s);
}

}  // namespace autonomy::estimation
