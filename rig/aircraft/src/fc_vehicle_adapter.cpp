#include "rig/aircraft/fc_vehicle_adapter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rig::aircraft {

using devices::FcSetpoint;
using vehicle::FlightControllerSetpoint;

namespace {
// The broadcast's acceleration is a filtered difference of velocities, as an
// estimator would produce; its time constant keeps the 1 kHz step noise out.
constexpr double kAccelerationFilterTau_s = 0.02;
}  // namespace

FcVehicleAdapter::FcVehicleAdapter(vehicle::Matrice100& mav,
                                   const firmware_bridge::field_frame::FieldFrame& field,
                                   double t_s)
    : mav_(mav), field_(field), t_s_(t_s), takeoff_z_m_(mav.state().p_world_m.z()) {
  v_prev_world_m_s_ = mav.state().v_world_m_s;
}

FcVehicleAdapter::~FcVehicleAdapter() {
  if (navigation_) mav_.set_state_estimate({});
}

void FcVehicleAdapter::use_realistic_sensors(const sensors::NavigationSensorParams& params,
                                             sensors::GnssAtmosphericError& atmosphere,
                                             std::uint64_t seed) {
  navigation_ = std::make_unique<sensors::NavigationSensors>(params, atmosphere, seed);
  step_navigation(t_s_);
  mav_.set_state_estimate([this](const vehicle::VehicleState& truth) { return estimated(truth); });
}

void FcVehicleAdapter::use_magnetometer(const sensors::MagnetometerParams& params,
                                        std::uint64_t seed) {
  magnetometer_ = std::make_unique<sensors::MagnetometerModel>(params, seed);
}

void FcVehicleAdapter::step_navigation(double t_s) {
  const vehicle::VehicleState s = mav_.state();
  sensors::NavigationSensorTruth truth;
  truth.state.p_ned_m = field_.ned_from_field(s.p_world_m);
  truth.state.v_ned_m_s = field_.ned_from_field(s.v_world_m_s);
  truth.state.q_ned_body = field_.q_ned_frd(s.q_world_body);
  truth.altitude_m = field_.geodetic_from_field(s.p_world_m).height_m;
  // The surface below is taken as the take-off level (the ground effect fades by 2 m).
  truth.height_agl_m = s.p_world_m.z() - takeoff_z_m_;
  truth.rotors_on = mav_.flight_controller().motors_are_on();
  const sensors::FusedNavigation& e = navigation_->step(t_s, truth);
  estimate_error_.p_world_m = field_.field_from_ned(e.p_ned_m) - s.p_world_m;
  estimate_error_.p_world_m.z() = e.height_above_takeoff_m - truth.height_agl_m;
  estimate_error_.v_world_m_s = field_.field_from_ned(e.v_ned_m_s) - s.v_world_m_s;
  estimate_error_.q_world = field_.q_field_flu(e.q_ned_body) * s.q_world_body.conjugate();
}

vehicle::VehicleState FcVehicleAdapter::estimated(const vehicle::VehicleState& truth) const {
  if (!navigation_) return truth;
  vehicle::VehicleState s = truth;
  s.p_world_m += estimate_error_.p_world_m;
  s.v_world_m_s += estimate_error_.v_world_m_s;
  s.q_world_body = (estimate_error_.q_world * truth.q_world_body).normalized();
  return s;
}

// The N1 latches its take-off height reference when the motors start, before its
// loops take their home point from the estimate (the same control step), so the
// height they hold and the height it broadcasts agree.
void FcVehicleAdapter::latch_takeoff_reference_if_motors_off() {
  if (navigation_ && !mav_.flight_controller().motors_are_on()) {
    navigation_->latch_takeoff_reference();
    // The fused height reads zero from here (its next step shows it).
    estimate_error_.p_world_m.z() = takeoff_z_m_ - mav_.state().p_world_m.z();
  }
}

void FcVehicleAdapter::update(double t_s) {
  const double dt = t_s - t_s_;
  if (dt <= 0) return;
  if (navigation_) step_navigation(t_s);
  if (magnetometer_) {
    // The magnetometer measures at the true attitude (NED -> FRD).
    magnetometer_sample_ = magnetometer_->step(dt, field_.q_ned_frd(mav_.state().q_world_body));
  }
  const Eigen::Vector3d v = mav_.state().v_world_m_s;
  const Eigen::Vector3d a = (v - v_prev_world_m_s_) / dt;
  const double k = dt / (kAccelerationFilterTau_s + dt);
  a_world_m_s2_ += k * (a - a_world_m_s2_);
  v_prev_world_m_s_ = v;
  t_s_ = t_s;
}

devices::FcVehicleState FcVehicleAdapter::state() const {
  const vehicle::VehicleState s = mav_.state();
  devices::FcVehicleState out;
  out.q_ground_body = field_.q_ned_frd(s.q_world_body);
  out.v_ground_m_s = field_.ned_from_field(s.v_world_m_s);
  out.a_ground_m_s2 = field_.ned_from_field(a_world_m_s2_);
  out.w_body_rad_s = firmware_bridge::field_frame::FieldFrame::frd_from_flu(s.w_body_rad_s);
  const auto g = field_.geodetic_from_field(s.p_world_m);
  constexpr double kRad = std::numbers::pi / 180.0;
  out.latitude_rad = g.latitude_deg * kRad;
  out.longitude_rad = g.longitude_deg * kRad;
  out.altitude_m = g.height_m;
  out.height_above_takeoff_m = s.p_world_m.z() - takeoff_z_m_;
  out.gps_health = 5;
  if (navigation_) {
    const sensors::FusedNavigation& e = navigation_->estimate();
    out.q_ground_body = e.q_ned_body;
    out.v_ground_m_s = e.v_ned_m_s;
    const auto ge = field_.geodetic_from_field(field_.field_from_ned(e.p_ned_m));
    out.latitude_rad = ge.latitude_deg * kRad;
    out.longitude_rad = ge.longitude_deg * kRad;
    out.altitude_m = e.altitude_m;
    out.height_above_takeoff_m = e.height_above_takeoff_m;
    out.gps_health = static_cast<std::uint8_t>(e.gps_health);
  }
  out.battery_pct = 100.0 * mav_.battery().state_of_charge();
  // The N1 has no foot switches (they are wired to the onboard computer): it
  // judges "on the ground" by its own landing detection, as the vehicle's inner
  // loop models it (standby, or finishing a landing it detected).
  const vehicle::FlightStatus status = mav_.flight_controller().status();
  out.on_ground = status == vehicle::FlightStatus::kStandby ||
                  status == vehicle::FlightStatus::kFinishingLanding;
  out.motors_on = mav_.flight_controller().motors_are_on();
  out.takeoff_task_done = mav_.flight_controller().status() == vehicle::FlightStatus::kInAir;
  out.rc.mode = rc_mode_;
  out.magnetometer_body_gauss = magnetometer_sample_.field_body_gauss;
  out.magnetometer_disturbed = magnetometer_sample_.disturbance_detected;
  return out;
}

void FcVehicleAdapter::set_motors(bool on) {
  if (on) {
    latch_takeoff_reference_if_motors_off();
    mav_.flight_controller().motors_on();
  } else {
    mav_.flight_controller().motors_off();
  }
}

void FcVehicleAdapter::start_task(devices::FcTask task) {
  auto& fc = mav_.flight_controller();
  switch (task) {
    case devices::FcTask::take_off:
      latch_takeoff_reference_if_motors_off();
      fc.take_off();
      break;
    case devices::FcTask::land:
      fc.land();
      break;
    case devices::FcTask::go_home:
      fc.go_home();
      break;
  }
}

FlightControllerSetpoint FcVehicleAdapter::to_vehicle(
    const FcSetpoint& sp, const firmware_bridge::field_frame::FieldFrame& field,
    double max_total_thrust_n) {
  FlightControllerSetpoint out;
  // Horizontal pair: DJI ground = north/east, body = forward/right; the vehicle's
  // ground = field x/y, body = forward/left.
  auto horizontal = [&](const Eigen::Vector2d& xy) -> Eigen::Vector2d {
    if (sp.frame == FcSetpoint::Frame::body) return {xy.x(), -xy.y()};
    const Eigen::Vector3d f = field.field_from_ned({xy.x(), xy.y(), 0.0});
    return {f.x(), f.y()};
  };
  out.frame = sp.frame == FcSetpoint::Frame::body ? vehicle::HorizontalFrame::kBody
                                                  : vehicle::HorizontalFrame::kGround;
  switch (sp.horizontal) {
    case FcSetpoint::Horizontal::tilt:
      // FRD roll lowers the right side, as the vehicle's roll does; FRD pitch
      // raises the nose, the vehicle's lowers it.
      out.horizontal = vehicle::HorizontalMode::kTiltAngle;
      out.x = sp.xy.x();
      out.y = -sp.xy.y();
      break;
    case FcSetpoint::Horizontal::velocity: {
      out.horizontal = vehicle::HorizontalMode::kVelocity;
      const Eigen::Vector2d v = horizontal(sp.xy);
      out.x = v.x();
      out.y = v.y();
      break;
    }
    case FcSetpoint::Horizontal::position_offset: {
      out.horizontal = vehicle::HorizontalMode::kPositionOffset;
      const Eigen::Vector2d d = horizontal(sp.xy);
      out.x = d.x();
      out.y = d.y();
      break;
    }
  }
  switch (sp.vertical) {
    case FcSetpoint::Vertical::velocity:
      out.vertical = vehicle::VerticalMode::kClimbRate;
      out.z = sp.z;
      break;
    case FcSetpoint::Vertical::height:
      out.vertical = vehicle::VerticalMode::kHeight;
      out.z = sp.z;
      break;
    case FcSetpoint::Vertical::thrust:
      out.vertical = vehicle::VerticalMode::kThrust;
      out.z = std::clamp(sp.z, 0.0, 1.0) * max_total_thrust_n;
      break;
  }
  if (sp.yaw_mode == FcSetpoint::Yaw::rate) {
    out.yaw_mode = vehicle::YawMode::kRate;
    out.yaw = -sp.yaw;  // clockwise about down is counter-clockwise negative about up
  } else {
    out.yaw_mode = vehicle::YawMode::kAngle;
    out.yaw = field.field_yaw_from_bearing(sp.yaw);
  }
  return out;
}

void FcVehicleAdapter::set_setpoint(const FcSetpoint& setpoint) {
  const auto& rotors = mav_.params().rotors;
  const double max_thrust_n =
      4.0 * rotors.thrust_coefficient * rotors.omega_max_rad_s * rotors.omega_max_rad_s;
  mav_.flight_controller().set_setpoint(to_vehicle(setpoint, field_, max_thrust_n), t_s_);
}

void FcVehicleAdapter::brake_and_hover() {
  FlightControllerSetpoint hover;
  hover.horizontal = vehicle::HorizontalMode::kVelocity;
  hover.frame = vehicle::HorizontalFrame::kGround;
  hover.vertical = vehicle::VerticalMode::kClimbRate;
  hover.yaw_mode = vehicle::YawMode::kRate;
  mav_.flight_controller().set_setpoint(hover, t_s_);
}

}  // namespace rig::aircraft
