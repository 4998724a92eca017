#pragma once
// JSON schemas (draft 2020-12, everything inline: no $ref, so every reader's
// schema support copes) of the run recording's channels; docs/recording.md
// describes them field by field. Vectors are {"x","y","z"} objects and
// quaternions {"w","x","y","z"}, so a plot path reads /truth/mav1.p_world_m.z.

#include <string_view>

namespace rig::record::schemas {

//! Schema names (the MCAP Schema.name of each channel).
inline constexpr std::string_view kMavTruth = "rig.MavTruth";
inline constexpr std::string_view kPlatformTruth = "rig.PlatformTruth";
inline constexpr std::string_view kFcBroadcast = "rig.FcBroadcast";
inline constexpr std::string_view kFcMovement = "rig.FcMovement";
inline constexpr std::string_view kDeviceCounters = "rig.DeviceCounters";
inline constexpr std::string_view kDownlink = "rig.Downlink";
inline constexpr std::string_view kMissionEvent = "rig.MissionEvent";
inline constexpr std::string_view kFaultEvent = "rig.FaultEvent";
inline constexpr std::string_view kPayloadTruth = "rig.PayloadTruth";

//! The schema text for each name above.
std::string_view mav_truth();
std::string_view platform_truth();
std::string_view fc_broadcast();
std::string_view fc_movement();
std::string_view device_counters();
std::string_view downlink();
std::string_view mission_event();
std::string_view fault_event();
std::string_view payload_truth();

}  // namespace rig::record::schemas
