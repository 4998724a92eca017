#include "autonomy/app/fc_state.hpp"

#include <cmath>
#include <numbers>

namespace autonomy::app {

namespace dji = firmware_bridge::dji;

FcState fc_state_from_broadcast(const drivers::DjiBroadcast& b,
                                const firmware_bridge::field_frame::FieldFrame& field,
                                double takeoff_ground_z_m) {
  const auto& d = b.data;
  FcState s;
  s.t_s = b.fc_time_s;
  s.ticks = d.time.ticks;
  const Eigen::Quaterniond q_ned_frd(d.q_ground_body.w, d.q_ground_body.x, d.q_ground_body.y,
                                     d.q_ground_body.z);
  const Eigen::Quaterniond q = field.q_field_flu(q_ned_frd.normalized());
  const Eigen::Vector3d x_axis = q * Eigen::Vector3d::UnitX();
  s.mav.yaw_rad = std::atan2(x_axis.y(), x_axis.x());
  // Roll and pitch relative to the heading frame (ZYX).
  const Eigen::Matrix3d r = q.toRotationMatrix();
  s.pitch_rad = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  s.roll_rad = std::atan2(r(2, 1), r(2, 2));

  // The M100 broadcasts velocity and acceleration north-east-up (Onboard-SDK 3.x).
  const auto& vg = d.velocity.v_ground_m_s;
  const Eigen::Vector3d v = field.field_from_ned({vg.x, vg.y, -vg.z});
  const Eigen::Vector3d a =
      field.field_from_ned({d.acceleration.x, d.acceleration.y, -d.acceleration.z});
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const Eigen::Vector3d p = field.field_from_geodetic(
      {d.position.latitude_rad * kDeg, d.position.longitude_rad * kDeg, field.origin().height_m});
  s.height_above_takeoff_m = d.position.height_m;
  s.gps_health = d.position.gps_health;
  s.mav.p_world_m = {p.x(), p.y(), takeoff_ground_z_m + d.position.height_m};
  s.mav.v_world_m_s = {v.x(), v.y(), v.z()};
  s.mav.a_world_m_s2 = {a.x(), a.y(), a.z()};
  switch (static_cast<dji::FlightStatus>(d.flight_status)) {
    case dji::FlightStatus::standby:
      s.status = missions::FcStatus::standby;
      break;
    case dji::FlightStatus::taking_off:
      s.status = missions::FcStatus::taking_off;
      break;
    case dji::FlightStatus::in_air:
      s.status = missions::FcStatus::in_air;
      break;
    case dji::FlightStatus::landing:
      s.status = missions::FcStatus::landing;
      break;
    case dji::FlightStatus::finishing_landing:
      s.status = missions::FcStatus::finishing_landing;
      break;
    default:
      s.status = missions::FcStatus::unknown;
      break;
  }
  return s;
}

dji::MovementControl movement_from_attitude(const planning::AttitudeCommand& c) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  dji::MovementControl m;
  m.mode.horizontal = dji::HorizontalMode::angle_deg;
  m.mode.vertical = dji::VerticalMode::velocity_m_s;
  m.mode.yaw = dji::YawMode::rate_deg_s;
  m.mode.frame = dji::HorizontalFrame::body;
  // FRD: positive roll lowers the right side (accelerates right), positive
  // pitch raises the nose (accelerates backward), positive yaw turns clockwise.
  m.x = static_cast<float>(-c.roll_rad * kDeg);
  m.y = static_cast<float>(-c.pitch_rad * kDeg);
  m.z = static_cast<float>(c.climb_rate_m_s);
  m.yaw = static_cast<float>(-c.yaw_rate_rad_s * kDeg);
  return m;
}

}  // namespace autonomy::app
