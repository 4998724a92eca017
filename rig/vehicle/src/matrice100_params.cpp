#include "rig/vehicle/matrice100_params.hpp"

#include <filesystem>

#include "firmware_bridge/params/eigen_values.hpp"

namespace rig::vehicle {

using firmware_bridge::params::ParameterNode;
using firmware_bridge::params::vector3;

namespace {

std::array<double, 4> four(const ParameterNode& n, const std::string& key) {
  const auto v = n.numbers(key, 4);
  return {v[0], v[1], v[2], v[3]};
}

AirframeParams load_airframe(const ParameterNode& n) {
  AirframeParams a;
  a.mass_kg = n.number("mass_kg");
  a.max_takeoff_mass_kg = n.number("max_takeoff_mass_kg");
  a.wheelbase_m = n.number("wheelbase_m");
  a.inertia_kg_m2 = vector3(n, "inertia_kg_m2");
  a.body_box_m = vector3(n, "body_box_m");
  a.drag_area_m2 = vector3(n, "body_drag_area_m2");
  a.frame_friction_mu = n.number("frame_friction_mu");
  for (int i = 0; i < 3; ++i) {
    if (!(a.inertia_kg_m2[i] > 0.0)) n.fail("inertia_kg_m2", "three positive moments");
    if (!(a.body_box_m[i] > 0.0)) n.fail("body_box_m", "three positive extents");
    if (a.drag_area_m2[i] < 0.0) n.fail("body_drag_area_m2", "three non-negative areas");
  }
  return a;
}

RotorParams load_rotors(const ParameterNode& n) {
  RotorParams r;
  r.arm_angles_rad = four(n, "arm_angles_rad");
  r.spin_directions = four(n, "spin_directions");
  for (double s : r.spin_directions) {
    if (s != 1.0 && s != -1.0) n.fail("spin_directions", "four values each +1 or -1");
  }
  r.height_m = n.number("height_m");
  r.thrust_coefficient = n.number("thrust_coefficient_n_s2");
  r.torque_coefficient = n.number("torque_coefficient_n_m_s2");
  r.omega_max_rad_s = n.number("omega_max_rad_s");
  r.omega_idle_rad_s = n.number("omega_idle_rad_s", 0.0, r.omega_max_rad_s);
  r.time_constant_s = n.number("motor_time_constant_s");
  r.efficiency = n.number("efficiency");
  return r;
}

BatteryParams load_battery(const ParameterNode& n) {
  BatteryParams b;
  b.capacity_wh = n.number("capacity_wh");
  b.usable_fraction = n.number("usable_fraction");
  b.voltage_full_v = n.number("voltage_full_v");
  b.voltage_empty_v = n.number("voltage_empty_v", 0.0, b.voltage_full_v);
  b.avionics_power_w = n.number("avionics_power_w");
  return b;
}

FeetParams load_feet(const ParameterNode& feet, const ParameterNode& magnets) {
  FeetParams f;
  const auto p = feet.numbers("positions_body_m", 12);
  for (std::size_t i = 0; i < 4; ++i)
    f.positions_body_m[i] = {p[3 * i], p[3 * i + 1], p[3 * i + 2]};
  f.pad_box_m = vector3(feet, "pad_box_m");
  f.friction_mu = feet.number("friction_mu");
  const auto s = feet.numbers("switch_offsets_foot_m", 4);
  f.switch_offsets_m = {Eigen::Vector2d(s[0], s[1]), Eigen::Vector2d(s[2], s[3])};
  f.switch_travel_m = feet.number("switch_travel_m");
  f.magnet_force_total_n = magnets.number("rated_force_total_n");
  f.magnet_range_m = magnets.number("range_m");
  return f;
}

FlightControllerParams load_fc(const ParameterNode& n) {
  FlightControllerParams c;
  c.control_rate_hz = n.number("control_rate_hz");
  c.attitude_time_constant_s = n.number("attitude_time_constant_s");
  c.attitude_gain = n.number("attitude_gain");
  c.attitude_tracking_gain_1_s = n.number("attitude_tracking_gain_1_s");
  c.rate_tracking_gain_1_s = n.number("rate_tracking_gain_1_s");
  c.tilt_max_rad = n.number("tilt_max_rad");
  c.climb_rate_max_m_s = n.number("climb_rate_max_m_s");
  c.descent_rate_max_m_s = n.number("descent_rate_max_m_s");
  c.yaw_rate_max_rad_s = n.number("yaw_rate_max_rad_s");
  c.yaw_rate_time_constant_s = n.number("yaw_rate_time_constant_s");
  c.yaw_acceleration_max_rad_s2 = n.number("yaw_acceleration_max_rad_s2");
  c.yaw_angle_gain_1_s = n.number("yaw_angle_gain_1_s");
  c.horizontal_speed_max_m_s = n.number("horizontal_speed_max_m_s");
  c.velocity_gain_1_s = n.number("velocity_gain_1_s");
  c.velocity_integral_gain_1_s2 = n.number("velocity_integral_gain_1_s2");
  c.velocity_integral_limit_m_s2 = n.number("velocity_integral_limit_m_s2");
  c.position_gain_1_s = n.number("position_gain_1_s");
  c.climb_gain_1_s = n.number("climb_gain_1_s");
  c.climb_integral_gain_1_s2 = n.number("climb_integral_gain_1_s2");
  c.climb_integral_band_m_s = n.number("climb_integral_band_m_s");
  c.climb_integral_limit_m_s2 = n.number("climb_integral_limit_m_s2");
  c.height_gain_1_s = n.number("height_gain_1_s");
  c.setpoint_timeout_s = n.number("setpoint_timeout_s");
  c.takeoff_height_m = n.number("takeoff_height_m");
  c.takeoff_climb_rate_m_s = n.number("takeoff_climb_rate_m_s");
  c.landing_descent_rate_m_s = n.number("landing_descent_rate_m_s");
  c.touchdown_speed_m_s = n.number("touchdown_speed_m_s");
  c.ground_detect_descent_m_s = n.number("ground_detect_descent_m_s");
  c.ground_detect_time_s = n.number("ground_detect_time_s");
  c.ground_detect_speed_m_s = n.number("ground_detect_speed_m_s");
  c.touchdown_time_s = n.number("touchdown_time_s");
  c.finishing_landing_time_s = n.number("finishing_landing_time_s");
  c.go_home_height_m = n.number("go_home_height_m");
  c.go_home_speed_m_s = n.number("go_home_speed_m_s");
  c.go_home_arrival_radius_m = n.number("go_home_arrival_radius_m");
  c.task_height_tolerance_m = n.number("task_height_tolerance_m");
  c.min_thrust_tilt_cos = n.number("min_thrust_tilt_cos");
  c.in_air_height_m = n.number("in_air_height_m");
  return c;
}

}  // namespace

Matrice100Params Matrice100Params::load(const ParameterNode& root) {
  Matrice100Params p;
  p.airframe = load_airframe(root.child("airframe"));
  p.rotors = load_rotors(root.child("rotors"));
  p.battery = load_battery(root.child("battery"));
  p.feet = load_feet(root.child("feet"), root.child("magnets"));
  p.flight_controller = load_fc(root.child("flight_controller"));
  return p;
}

Matrice100Params Matrice100Params::load_default(const std::string& models_dir) {
  return load(
      ParameterNode::load_file(std::filesystem::path(models_dir) / "vehicles" / "matrice100.yaml"));
}

}  // namespace rig::vehicle
