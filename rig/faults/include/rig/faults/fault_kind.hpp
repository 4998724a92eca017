#pragma once
// The kinds of fault a scenario may schedule, the devices each acts on, and
// the parameters each takes. docs/faults.md describes every kind.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rig::faults {

enum class FaultKind : std::uint8_t {
  gnss_drift_scale,
  gnss_jump,
  gnss_outage,
  baro_drift_ramp,
  lidar_sunlight,
  lidar_no_return,
  foot_switch_stuck,
  rod_switch_stuck,
  weak_magnet,
  serial_byte_loss,
  serial_corruption,
  serial_latency,
  serial_disconnect,
  can_bus_off,
  compass_failsafe,
  motor_failure,
  wind_gust,
  radio_loss,
  radio_latency,
  radio_partition,
  camera_disconnect,
};

//! What a kind needs to know about itself for validation.
struct FaultKindInfo {
  FaultKind kind;
  std::string_view name;                     //!< as written in a scenario
  std::vector<std::string_view> devices;     //!< device names it acts on ("fc", "world/wind")
  std::vector<std::string_view> parameters;  //!< its parameter keys
  bool needs_realistic_sensors = false;      //!< acts on the sensor error models
};

//! Every kind, in declaration order.
std::span<const FaultKindInfo> fault_kinds();
//! The info of a kind.
const FaultKindInfo& info(FaultKind kind);
//! The scenario name of a kind.
std::string_view to_string(FaultKind kind);
//! The kind of a scenario name, if any.
std::optional<FaultKind> kind_from_string(std::string_view name);
//! "gnss_drift_scale, gnss_jump, ..." for messages.
std::string valid_kinds_text();

}  // namespace rig::faults
