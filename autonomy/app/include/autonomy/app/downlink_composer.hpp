#pragma once
// The telemetry downlink's messages (firmware_bridge/telemetry/downlink.hpp):
// what the step knows of the aircraft, its last command and the target, plus
// what happened since the previous message (the newest fused detections, at
// most kMaxDownlinkDetections, and the mission's events). Sending is the
// caller's; this holds the pending items and the sequence number.

#include <optional>
#include <string>
#include <vector>

#include "autonomy/app/target_tracker.hpp"
#include "autonomy/missions/mission_io.hpp"
#include "autonomy/planning/mpc.hpp"
#include "firmware_bridge/telemetry/downlink.hpp"

namespace autonomy::app {

//! The state one message reports.
struct DownlinkSample {
  double t_fc_s = 0;                                 //!< flight-controller time of the step [s]
  std::string mission_state{};                       //!< the mission's state name
  planning::MavState mav{};                          //!< corrected position, velocity, yaw
  planning::AttitudeCommand command{};               //!< the step's command
  std::optional<missions::TargetEstimate> target{};  //!< the target estimate, if any
  std::optional<double> height_offset_m{};           //!< visual height correction in use [m]
};

class DownlinkComposer {
 public:
  explicit DownlinkComposer(std::string vehicle) : vehicle_(std::move(vehicle)) {}

  //! Detections fused in a step; only the newest kMaxDownlinkDetections are kept.
  void add_detections(const std::vector<FusedDetection>& fused);
  //! A mission event, for the next message.
  void add_event(const std::string& event) { events_.push_back(event); }
  //! The next message (sequence numbers count from 0); takes the pending detections and events.
  firmware_bridge::telemetry::DownlinkMessage compose(const DownlinkSample& sample);

 private:
  std::string vehicle_;
  std::uint64_t seq_ = 0;
  std::vector<FusedDetection> detections_;
  std::vector<std::string> events_;
};

}  // namespace autonomy::app
