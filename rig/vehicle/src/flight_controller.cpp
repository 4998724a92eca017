#include "rig/vehicle/flight_controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rig::vehicle {

namespace {

double wrap(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

double yaw_of(const Eigen::Matrix3d& r) {
  return std::atan2(r(1, 0), r(0, 0));
}

Eigen::Vector2d heading_to_world(const Eigen::Vector2d& v, double yaw) {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

Eigen::Vector2d clip_norm(const Eigen::Vector2d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector2d(v * (limit / n)) : v;
}

Eigen::Matrix3d zyx(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d vee(const Eigen::Matrix3d& m) {
  return {m(2, 1), m(0, 2), m(1, 0)};
}

// First-order step toward `target`, exact for a target held over dt.
double lag(double value, double target, double dt, double tau) {
  return value + (1.0 - std::exp(-dt / tau)) * (target - value);
}

}  // namespace

FlightController::FlightController(const FlightControllerParams& params,
                                   const AirframeParams& airframe, const RotorMixer& mixer,
                                   double gravity_m_s2)
    : p_(params),
      airframe_(airframe),
      mixer_(mixer),
      g_(gravity_m_s2),
      dt_nominal_(1.0 / params.control_rate_hz) {}

CommandResult FlightController::motors_on() {
  if (status_ != FlightStatus::kStandby) {
    ++counters_.rejected_commands;
    return CommandResult::kRejected;
  }
  if (!motors_on_) set_home_pending_ = true;
  motors_on_ = true;
  return CommandResult::kAccepted;
}

CommandResult FlightController::motors_off() {
  motors_on_ = false;
  status_ = FlightStatus::kStandby;
  task_ = FlightTask::kNone;
  failsafe_ = false;
  takeoff_pending_ = land_pending_ = go_home_pending_ = false;
  return CommandResult::kAccepted;
}

CommandResult FlightController::take_off() {
  if (status_ != FlightStatus::kStandby) {
    ++counters_.rejected_commands;
    return CommandResult::kRejected;
  }
  if (!motors_on_) set_home_pending_ = true;
  motors_on_ = true;
  takeoff_pending_ = true;
  return CommandResult::kAccepted;
}

CommandResult FlightController::land() {
  if (status_ != FlightStatus::kInAir || task_ == FlightTask::kTakeOff) {
    ++counters_.rejected_commands;
    return CommandResult::kRejected;
  }
  land_pending_ = true;
  return CommandResult::kAccepted;
}

CommandResult FlightController::go_home() {
  if (status_ != FlightStatus::kInAir) {
    ++counters_.rejected_commands;
    return CommandResult::kRejected;
  }
  go_home_pending_ = true;
  return CommandResult::kAccepted;
}

void FlightController::set_setpoint(const FlightControllerSetpoint& setpoint, double stamp_s) {
  ++counters_.setpoints;
  if (!motors_on_ || task_ != FlightTask::kNone || status_ == FlightStatus::kFinishingLanding) {
    ++counters_.setpoints_ignored;
    return;
  }
  setpoint_ = setpoint;
  setpoint_stamp_s_ = stamp_s;
  setpoint_pending_ = true;
}

FlightController::Command FlightController::resolve(const FlightControllerSetpoint& sp,
                                                    const VehicleState& s) const {
  const double yaw = yaw_of(s.q_world_body.toRotationMatrix());
  Command c;
  c.horizontal = sp.horizontal;
  c.speed_limit_m_s = p_.horizontal_speed_max_m_s;
  const Eigen::Vector2d xy(sp.x, sp.y);
  const bool body = sp.frame == HorizontalFrame::kBody;
  switch (sp.horizontal) {
    case HorizontalMode::kTiltAngle:
      c.xy = xy;
      break;
    case HorizontalMode::kVelocity:
      c.xy = body ? heading_to_world(xy, yaw) : xy;
      break;
    case HorizontalMode::kPositionOffset:
      c.xy = s.p_world_m.head<2>() + (body ? heading_to_world(xy, yaw) : xy);
      break;
  }
  c.vertical = sp.vertical;
  c.z = sp.z;
  c.climb_limit_m_s = p_.climb_rate_max_m_s;
  c.descent_limit_m_s = p_.descent_rate_max_m_s;
  c.yaw_mode = sp.yaw_mode;
  c.yaw = sp.yaw;
  return c;
}

FlightController::Command FlightController::hold_here(const VehicleState& s) const {
  Command c;
  c.horizontal = HorizontalMode::kPositionOffset;  // xy holds an absolute target
  c.xy = s.p_world_m.head<2>();
  c.speed_limit_m_s = p_.horizontal_speed_max_m_s;
  c.vertical = VerticalMode::kHeight;
  c.z = height_m(s);
  c.climb_limit_m_s = p_.climb_rate_max_m_s;
  c.descent_limit_m_s = p_.descent_rate_max_m_s;
  c.yaw_mode = YawMode::kAngle;
  c.yaw = yaw_of(s.q_world_body.toRotationMatrix());
  return c;
}

void FlightController::reset_loops(const VehicleState& s) {
  const Eigen::Matrix3d r = s.q_world_body.toRotationMatrix();
  yaw_ref_ = yaw_of(r);
  roll_ref_ = pitch_ref_ = yaw_rate_ref_ = 0.0;
  climb_integral_ = 0.0;
  velocity_integral_.setZero();
}

void FlightController::begin_landing(const VehicleState& s) {
  status_ = FlightStatus::kLanding;
  task_ = FlightTask::kLand;
  hovering_ = false;
  hold_cmd_ = hold_here(s);
  hold_cmd_.vertical = VerticalMode::kClimbRate;
  hold_cmd_.z = -p_.landing_descent_rate_m_s;
  touchdown_since_s_ = -1.0;
}

void FlightController::process_requests(const VehicleState& s) {
  if (set_home_pending_) {
    home_world_m_ = s.p_world_m;
    reset_loops(s);
    set_home_pending_ = false;
  }
  if (takeoff_pending_) {
    takeoff_pending_ = false;
    status_ = FlightStatus::kTakingOff;
    task_ = FlightTask::kTakeOff;
    hold_cmd_ = hold_here(s);
    hold_cmd_.z = height_m(s) + p_.takeoff_height_m;
    hold_cmd_.climb_limit_m_s = p_.takeoff_climb_rate_m_s;
  }
  if (land_pending_) {
    land_pending_ = false;
    begin_landing(s);
  }
  if (go_home_pending_) {
    go_home_pending_ = false;
    task_ = FlightTask::kGoHome;
    go_home_phase_ = GoHomePhase::kClimb;
    go_home_height_m_ = std::max(height_m(s), p_.go_home_height_m);
    hold_cmd_ = hold_here(s);
    hold_cmd_.z = go_home_height_m_;
  }
  if (setpoint_pending_) {
    setpoint_pending_ = false;
    setpoint_cmd_ = resolve(setpoint_, s);
    have_setpoint_ = true;
  }
}

FlightController::Command FlightController::choose_command(const VehicleState& s, double t_s) {
  const bool fresh = have_setpoint_ && t_s - setpoint_stamp_s_ <= p_.setpoint_timeout_s;
  switch (task_) {
    case FlightTask::kTakeOff:
      if (height_m(s) >= hold_cmd_.z - p_.task_height_tolerance_m) {
        status_ = FlightStatus::kInAir;
        task_ = FlightTask::kNone;
        hovering_ = true;  // keep holding the take-off point until setpoints come
      }
      return hold_cmd_;
    case FlightTask::kLand:
      return hold_cmd_;
    case FlightTask::kGoHome: {
      const Eigen::Vector2d to_home = home_world_m_.head<2>() - s.p_world_m.head<2>();
      if (go_home_phase_ == GoHomePhase::kClimb &&
          std::abs(height_m(s) - go_home_height_m_) < p_.task_height_tolerance_m) {
        go_home_phase_ = GoHomePhase::kCruise;
        hold_cmd_.xy = home_world_m_.head<2>();
        hold_cmd_.speed_limit_m_s = p_.go_home_speed_m_s;
        hold_cmd_.yaw = yaw_of(s.q_world_body.toRotationMatrix());
      }
      if (go_home_phase_ == GoHomePhase::kCruise && to_home.norm() < p_.go_home_arrival_radius_m) {
        begin_landing(s);
      }
      return hold_cmd_;
    }
    case FlightTask::kNone:
      break;
  }
  if (status_ == FlightStatus::kInAir && !fresh) {
    if (!hovering_) {
      // Hold where the setpoints stopped (or where the task ended).
      hovering_ = true;
      hold_cmd_ = hold_here(s);
      failsafe_ = have_setpoint_;
      if (failsafe_) ++counters_.failsafe_entries;
    }
    return hold_cmd_;
  }
  hovering_ = false;
  failsafe_ = false;
  return setpoint_cmd_;
}

// The N1's landing detection under SDK control: a descent commanded and none
// happening (the feet stand on something) ends the flight as the landing task
// does, so the autonomy can press a MAV onto a moving platform and have the
// rotors stop there.
bool FlightController::ground_detected(const Command& c, const VehicleState& s, double t_s) {
  const bool pressing = status_ == FlightStatus::kInAir && task_ == FlightTask::kNone &&
                        !hovering_ && c.vertical == VerticalMode::kClimbRate &&
                        c.z <= -p_.ground_detect_descent_m_s &&
                        s.v_world_m_s.z() > -p_.ground_detect_speed_m_s;
  if (!pressing) {
    ground_since_s_ = -1.0;
    return false;
  }
  if (ground_since_s_ < 0.0) ground_since_s_ = t_s;
  return t_s - ground_since_s_ >= p_.ground_detect_time_s;
}

std::array<double, 4> FlightController::idle() const {
  const double w = mixer_.params().omega_idle_rad_s;
  return {w, w, w, w};
}

std::array<double, 4> FlightController::update(const VehicleState& s, double t_s) {
  const double dt = last_t_s_ >= 0.0 && t_s > last_t_s_ ? t_s - last_t_s_ : dt_nominal_;
  last_t_s_ = t_s;
  process_requests(s);
  if (!motors_on_) {
    thrust_cmd_n_ = 0.0;
    return {0.0, 0.0, 0.0, 0.0};
  }
  if (status_ == FlightStatus::kFinishingLanding) {
    if (t_s - finishing_since_s_ >= p_.finishing_landing_time_s) motors_off();
    thrust_cmd_n_ = 0.0;
    return motors_on_ ? idle() : std::array<double, 4>{};
  }
  const bool fresh = have_setpoint_ && t_s - setpoint_stamp_s_ <= p_.setpoint_timeout_s;
  if (status_ == FlightStatus::kStandby && task_ == FlightTask::kNone) {
    if (!fresh) {
      reset_loops(s);
      thrust_cmd_n_ = 0.0;
      return idle();
    }
    if (height_m(s) > p_.in_air_height_m) status_ = FlightStatus::kInAir;
  }
  const Command c = choose_command(s, t_s);
  if (ground_detected(c, s, t_s)) {
    status_ = FlightStatus::kFinishingLanding;
    finishing_since_s_ = t_s;
    have_setpoint_ = false;
    return idle();
  }
  if (status_ == FlightStatus::kLanding) {
    const bool slow = s.v_world_m_s.z() > -p_.touchdown_speed_m_s;
    if (!slow) {
      touchdown_since_s_ = -1.0;
    } else if (touchdown_since_s_ < 0.0) {
      touchdown_since_s_ = t_s;
    } else if (t_s - touchdown_since_s_ >= p_.touchdown_time_s) {
      status_ = FlightStatus::kFinishingLanding;
      task_ = FlightTask::kNone;
      finishing_since_s_ = t_s;
      have_setpoint_ = false;
      return idle();
    }
  }
  return control(c, s, dt);
}

// Linear near the target, and never faster than lets the heading stop at the
// yaw acceleration limit (a square-root law): no overshoot on large turns.
double FlightController::yaw_angle_rate(double error_rad) const {
  const double linear = p_.yaw_angle_gain_1_s * error_rad;
  const double stoppable = std::sqrt(2.0 * p_.yaw_acceleration_max_rad_s2 * std::abs(error_rad));
  return std::copysign(std::min(std::abs(linear), stoppable), error_rad);
}

std::array<double, 4> FlightController::control(const Command& c, const VehicleState& s,
                                                double dt) {
  const Eigen::Matrix3d r = s.q_world_body.toRotationMatrix();
  const double yaw = yaw_of(r);
  // Horizontal: tilt command.
  double roll_cmd = 0.0;
  double pitch_cmd = 0.0;
  if (c.horizontal == HorizontalMode::kTiltAngle) {
    roll_cmd = c.xy.x();
    pitch_cmd = c.xy.y();
    velocity_integral_.setZero();  // no stale wind estimate when velocity control resumes
  } else {
    Eigen::Vector2d v_des = c.xy;
    if (c.horizontal == HorizontalMode::kPositionOffset) {
      v_des = p_.position_gain_1_s * (c.xy - s.p_world_m.head<2>());
    }
    v_des = clip_norm(v_des, c.speed_limit_m_s);
    const Eigen::Vector2d e = v_des - s.v_world_m_s.head<2>();
    velocity_integral_ = clip_norm(velocity_integral_ + p_.velocity_integral_gain_1_s2 * e * dt,
                                   p_.velocity_integral_limit_m_s2);
    const Eigen::Vector2d a = p_.velocity_gain_1_s * e + velocity_integral_;
    const double a_fwd = std::cos(yaw) * a.x() + std::sin(yaw) * a.y();
    const double a_left = -std::sin(yaw) * a.x() + std::cos(yaw) * a.y();
    pitch_cmd = std::atan2(a_fwd, g_);
    roll_cmd = std::atan2(-a_left * std::cos(pitch_cmd), g_);
  }
  const double tilt = p_.tilt_max_rad;
  roll_cmd = std::clamp(p_.attitude_gain * roll_cmd, -tilt, tilt);
  pitch_cmd = std::clamp(p_.attitude_gain * pitch_cmd, -tilt, tilt);
  const double tau = p_.attitude_time_constant_s;
  const double roll_rate_ref = (roll_cmd - roll_ref_) / tau;
  const double pitch_rate_ref = (pitch_cmd - pitch_ref_) / tau;
  roll_ref_ = lag(roll_ref_, roll_cmd, dt, tau);
  pitch_ref_ = lag(pitch_ref_, pitch_cmd, dt, tau);

  // Yaw: rate command, first-order rate reference, integrated heading reference.
  const double yaw_limit = p_.yaw_rate_max_rad_s;
  const double rate_cmd =
      c.yaw_mode == YawMode::kRate
          ? std::clamp(c.yaw, -yaw_limit, yaw_limit)
          : std::clamp(yaw_angle_rate(wrap(c.yaw - yaw)), -yaw_limit, yaw_limit);
  // First-order toward the command, slewed to what the rotors can do.
  const double max_change = p_.yaw_acceleration_max_rad_s2 * dt;
  yaw_rate_ref_ +=
      std::clamp(lag(yaw_rate_ref_, rate_cmd, dt, p_.yaw_rate_time_constant_s) - yaw_rate_ref_,
                 -max_change, max_change);
  // The heading reference may lead the heading by what the rate loop can catch up in one tau.
  const double lead = yaw_limit * p_.yaw_rate_time_constant_s;
  yaw_ref_ = yaw + std::clamp(wrap(yaw_ref_ + yaw_rate_ref_ * dt - yaw), -lead, lead);

  // Vertical: total thrust.
  const double cos_tilt = std::max(r(2, 2), p_.min_thrust_tilt_cos);
  if (c.vertical == VerticalMode::kThrust) {
    thrust_cmd_n_ = std::clamp(c.z, 0.0, 4.0 * mixer_.max_thrust_n());
  } else {
    const double climb_des =
        c.vertical == VerticalMode::kClimbRate ? c.z : p_.height_gain_1_s * (c.z - height_m(s));
    const double vz_des = std::clamp(climb_des, -c.descent_limit_m_s, c.climb_limit_m_s);
    const double e = vz_des - s.v_world_m_s.z();
    if (std::abs(e) < p_.climb_integral_band_m_s)
      climb_integral_ += p_.climb_integral_gain_1_s2 * e * dt;
    climb_integral_ =
        std::clamp(climb_integral_, -p_.climb_integral_limit_m_s2, p_.climb_integral_limit_m_s2);
    const double a_z = p_.climb_gain_1_s * e + climb_integral_;
    thrust_cmd_n_ = std::max(0.0, airframe_.mass_kg * (g_ + a_z) / cos_tilt);
  }

  // Attitude tracking on SO(3) (Lee et al.), then the body-rate loop.
  const Eigen::Matrix3d r_des = zyx(yaw_ref_, pitch_ref_, roll_ref_);
  const Eigen::Vector3d e_r = 0.5 * vee(r_des.transpose() * r - r.transpose() * r_des);
  const double sr = std::sin(roll_ref_);
  const double cr = std::cos(roll_ref_);
  const double sp = std::sin(pitch_ref_);
  const double cp = std::cos(pitch_ref_);
  const Eigen::Vector3d w_des_ref(roll_rate_ref - sp * yaw_rate_ref_,
                                  cr * pitch_rate_ref + sr * cp * yaw_rate_ref_,
                                  -sr * pitch_rate_ref + cr * cp * yaw_rate_ref_);
  Eigen::Vector3d w_cmd = r.transpose() * r_des * w_des_ref - p_.attitude_tracking_gain_1_s * e_r;
  w_cmd.z() = std::clamp(w_cmd.z(), -yaw_limit, yaw_limit);
  const Eigen::Vector3d& w = s.w_body_rad_s;
  const Eigen::Vector3d inertia = airframe_.inertia_kg_m2;
  const Eigen::Vector3d alpha = p_.rate_tracking_gain_1_s * (w_cmd - w);
  const Eigen::Vector3d torque = inertia.cwiseProduct(alpha) + w.cross(inertia.cwiseProduct(w));
  return mixer_.speeds_for({thrust_cmd_n_, torque});
}

}  // namespace rig::vehicle
