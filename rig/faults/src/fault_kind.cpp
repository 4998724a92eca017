#include "rig/faults/fault_kind.hpp"

#include <array>

namespace rig::faults {

namespace {

// Device names: "<vehicle id>/<device>" for the names without a slash here,
// the name itself for world devices.
const std::array<FaultKindInfo, 21>& table() {
  static const std::array<FaultKindInfo, 21> kinds{{
      {FaultKind::gnss_drift_scale, "gnss_drift_scale", {"world/gnss_atmosphere"}, {"scale"}, true},
      {FaultKind::gnss_jump, "gnss_jump", {"gnss"}, {"offset_ned_m"}, true},
      {FaultKind::gnss_outage, "gnss_outage", {"gnss"}, {}, true},
      {FaultKind::baro_drift_ramp, "baro_drift_ramp", {"baro"}, {"rate_m_s"}, true},
      {FaultKind::lidar_sunlight, "lidar_sunlight", {"lidar"}, {}, false},
      {FaultKind::lidar_no_return, "lidar_no_return", {"lidar"}, {}, false},
      {FaultKind::foot_switch_stuck, "foot_switch_stuck", {"feet"}, {"switches", "state"}, false},
      {FaultKind::rod_switch_stuck, "rod_switch_stuck", {"gripper"}, {"state"}, false},
      {FaultKind::weak_magnet, "weak_magnet", {"feet", "gripper"}, {"force_scale"}, false},
      {FaultKind::serial_byte_loss,
       "serial_byte_loss",
       {"fc", "feet"},
       {"probability", "direction"},
       false},
      {FaultKind::serial_corruption,
       "serial_corruption",
       {"fc", "feet"},
       {"probability", "direction"},
       false},
      {FaultKind::serial_latency,
       "serial_latency",
       {"fc", "feet"},
       {"latency_s", "direction"},
       false},
      {FaultKind::serial_disconnect, "serial_disconnect", {"fc", "feet"}, {}, false},
      {FaultKind::can_bus_off, "can_bus_off", {"payload"}, {}, false},
      {FaultKind::compass_failsafe, "compass_failsafe", {"fc"}, {"field_gauss"}, false},
      {FaultKind::motor_failure, "motor_failure", {"motors"}, {"rotor", "thrust_scale"}, false},
      {FaultKind::wind_gust, "wind_gust", {"world/wind"}, {"gust_world_m_s", "rise_time_s"}, false},
      // The radio relay: a MAV's links both ways, every link, or the base station's.
      {FaultKind::radio_loss,
       "radio_loss",
       {"radio", "world/radio", "world/basestation_radio"},
       {"probability"},
       false},
      {FaultKind::radio_latency,
       "radio_latency",
       {"radio", "world/radio", "world/basestation_radio"},
       {"latency_s"},
       false},
      {FaultKind::radio_partition,
       "radio_partition",
       {"radio", "world/radio", "world/basestation_radio"},
       {},
       false},
      // One camera of the MAV's (by the autonomy's name) off the USB bus.
      {FaultKind::camera_disconnect, "camera_disconnect", {"cameras"}, {"camera"}, false},
  }};
  return kinds;
}

}  // namespace

std::span<const FaultKindInfo> fault_kinds() {
  return table();
}

const FaultKindInfo& info(FaultKind kind) {
  return table()[static_cast<std::size_t>(kind)];
}

std::string_view to_string(FaultKind kind) {
  return info(kind).name;
}

std::optional<FaultKind> kind_from_string(std::string_view name) {
  for (const auto& k : table()) {
    if (k.name == name) return k.kind;
  }
  return std::nullopt;
}

std::string valid_kinds_text() {
  std::string out;
  for (const auto& k : table()) {
    if (!out.empty()) out += ", ";
    out += k.name;
  }
  return out;
}

}  // namespace rig::faults
