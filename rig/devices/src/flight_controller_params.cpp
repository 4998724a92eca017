#include "rig/devices/flight_controller_params.hpp"

#include <numbers>

namespace rig::devices {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr std::array<const char*, firmware_bridge::dji::kBroadcastItems> kRateKeys{
    "time_hz",         "quaternion_hz",    "acceleration_hz", "velocity_hz",
    "angular_rate_hz", "position_hz",      "magnetometer_hz", "rc_hz",
    "gimbal_hz",       "flight_status_hz", "battery_hz",      "control_device_hz"};
}  // namespace

FlightControllerParams FlightControllerParams::load(
    const firmware_bridge::params::ParameterNode& root) {
  FlightControllerParams p;
  const auto id = root.child("identity");
  p.serial_number = id.text("serial_number");
  if (p.serial_number.size() != 10) id.fail("serial_number", "exactly 10 characters");
  for (const char c : p.serial_number) {
    if (c < 0x21 || c > 0x7E) id.fail("serial_number", "printable characters");
  }
  p.version_name = id.text("version_name");
  if (p.version_name.size() > 31) id.fail("version_name", "at most 31 characters");
  if (!firmware_bridge::dji::parse_version_name(p.version_name)) {
    id.fail("version_name", "a name like 'SDK-v1.0 BETA M100-03.01.01.00'");
  }
  p.version_crc = static_cast<std::uint32_t>(id.integer("version_crc", 0, 0xFFFFFFFFLL));
  for (int b = 0; b < 4; ++b) {
    if (((p.version_crc >> (8 * b)) & 0xFFU) == 0) id.fail("version_crc", "no zero byte");
  }
  p.firmware_version = static_cast<std::uint32_t>(id.integer("firmware_version", 0, 0xFFFFFFFFLL));
  p.api_level = static_cast<std::uint32_t>(id.integer("api_level", 0, 255));

  const auto serial = root.child("serial");
  p.baud_rate = serial.number("baud_rate");
  p.reply_latency_s = serial.number("reply_latency_s");
  p.max_frame_size = static_cast<std::size_t>(serial.integer("max_frame_size", 16, 1023));

  const auto c = root.child("control");
  p.movement_timeout_s = c.number("movement_timeout_s");
  p.takeoff_complete_height_m = c.number("takeoff_complete_height_m");
  p.liftoff_height_m = c.number("liftoff_height_m");
  p.takeoff_timeout_s = c.number("takeoff_timeout_s");
  p.finishing_landing_s = c.number("finishing_landing_s");
  p.go_home_min_gps_health = static_cast<std::uint8_t>(c.integer("go_home_min_gps_health", 0, 5));

  const auto l = root.child("limits");
  p.max_tilt_rad = l.number("max_tilt_deg") * kDeg;
  p.max_vertical_velocity_m_s = l.number("max_vertical_velocity_m_s");
  p.max_yaw_rate_rad_s = l.number("max_yaw_rate_deg_s") * kDeg;
  p.max_horizontal_velocity_m_s = l.number("max_horizontal_velocity_m_s");
  p.max_height_m = l.number("max_height_m");
  p.max_position_offset_m = l.number("max_position_offset_m");

  const auto compass = root.child("compass");
  p.compass_failsafe_debounce_s = compass.number("failsafe_debounce_s");
  p.compass_recovery_s = compass.number("recovery_s");
  p.magnetometer_counts_per_gauss = compass.number("magnetometer_counts_per_gauss");

  const auto r = root.child("broadcast_default_rates");
  for (std::size_t i = 0; i < kRateKeys.size(); ++i) {
    const auto hz = r.integer(kRateKeys[i], 0, 100);
    if (hz != 0 && hz != 1 && hz != 10 && hz != 50 && hz != 100) {
      r.fail(kRateKeys[i], "one of 0, 1, 10, 50, 100");
    }
    p.default_rates_hz[i] = static_cast<unsigned>(hz);
  }
  return p;
}

FlightControllerParams FlightControllerParams::load_file(const std::filesystem::path& path) {
  return load(firmware_bridge::params::ParameterNode::load_file(path));
}

}  // namespace rig::devices
