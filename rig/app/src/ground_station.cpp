#include "rig/app/ground_station.hpp"

namespace rig::app {

GroundStation::GroundStation(const std::vector<std::string>& mav_ids) {
  for (const auto& id : mav_ids) reports_.push_back({.id = id});
}

std::optional<DownlinkReceipt> GroundStation::take(std::span<const std::uint8_t> datagram) {
  auto message = firmware_bridge::telemetry::decode_downlink(datagram);
  if (!message) {
    ++malformed_;
    return std::nullopt;
  }
  DownlinkReceipt receipt{.message = std::move(*message)};
  const auto& m = receipt.message;
  bool known = false;
  for (auto& r : reports_) {
    if (r.id != m.vehicle) continue;
    known = true;
    if (m.height_offset_m) r.corrected_height_m = m.p_world_m[2];
    if (m.mission_state != r.state) {
      r.state = m.mission_state;
      receipt.state_changed = true;
    }
    for (const auto& e : m.events) {
      if (e == "first_detection" && !r.t_first_detection_s) r.t_first_detection_s = m.t_fc_s;
    }
  }
  if (!known) ++unknown_vehicle_;
  return receipt;
}

}  // namespace rig::app
