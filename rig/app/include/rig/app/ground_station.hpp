#pragma once
// The rig's ground station on the radio: it reads every MAV's downlink
// (firmware_bridge/telemetry/downlink.hpp) as the relay delivers it and keeps
// what the run reports per MAV: the mission state, the first detection, the
// height the autonomy corrected visually. Malformed datagrams are counted and
// otherwise ignored.

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "firmware_bridge/telemetry/downlink.hpp"

namespace rig::app {

//! What the ground knows of one MAV's mission.
struct MissionReport {
  std::string id{};
  std::string state = "-";                      //!< the mission state last reported
  std::optional<double> t_first_detection_s{};  //!< FC time of the "first_detection" event [s]
  //! The autonomy's own height once it corrects the barometer visually [m]; NaN before.
  double corrected_height_m = std::numeric_limits<double>::quiet_NaN();
};

//! One downlink message taken, and whether it changed its MAV's mission state.
struct DownlinkReceipt {
  firmware_bridge::telemetry::DownlinkMessage message{};
  bool state_changed = false;
};

class GroundStation {
 public:
  explicit GroundStation(const std::vector<std::string>& mav_ids);
  //! Decodes one datagram; none if it is malformed (counted).
  std::optional<DownlinkReceipt> take(std::span<const std::uint8_t> datagram);

  const std::vector<MissionReport>& reports() const { return reports_; }
  std::uint64_t malformed() const { return malformed_; }
  std::uint64_t unknown_vehicle() const { return unknown_vehicle_; }

 private:
  std::vector<MissionReport> reports_;
  std::uint64_t malformed_ = 0;
  std::uint64_t unknown_vehicle_ = 0;
};

}  // namespace rig::app
