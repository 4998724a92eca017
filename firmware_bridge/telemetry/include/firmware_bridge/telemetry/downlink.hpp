#pragma once
// The telemetry downlink: what each MAV tells the ground (5 Hz, UDP), as the
// paper's MAVs sent their world state to the ground station. One JSON object
// per datagram, declared once here and used by the autonomy (sender), the
// rig's radio relay and recorder, and the base station (receivers).
//
//   {"type": "downlink", "version": 1, "vehicle": "mav1", "seq": 42,
//    "t_fc_s": 12.34,                     // flight-controller time of the sample
//    "mission_state": "approach",
//    "p_world_m": [x, y, z], "v_world_m_s": [vx, vy, vz], "yaw_rad": 0.1,
//    "setpoint": {"roll_rad": 0, "pitch_rad": 0, "climb_m_s": 0, "yaw_rate_rad_s": 0},
//    "target": {"p_world_m": [x, y], "v_world_m_s": [vx, vy], "visible": true},  // optional
//    "detections": [{"camera": 0, "t_fc_s": 12.31, "p_world_m": [x, y],        // optional,
//                    "confidence": 0.93, "tracking": true}],   // fused since the previous one
//    "height_offset_m": -0.42,            // optional: visual height correction in use
//    "events": ["first_detection"]}       // optional, since the previous message
//
// Decoding checks every field's type and tells which one was wrong; a datagram
// that does not decode is counted by the receiver, never trusted.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace firmware_bridge::telemetry {

inline constexpr int kDownlinkVersion = 1;

struct DownlinkSetpoint {
  double roll_rad = 0;        //!< commanded roll [rad]
  double pitch_rad = 0;       //!< commanded pitch [rad]
  double climb_m_s = 0;       //!< commanded climb rate, up positive [m/s]
  double yaw_rate_rad_s = 0;  //!< commanded yaw rate [rad/s]
  bool operator==(const DownlinkSetpoint&) const = default;
};

struct DownlinkTarget {
  std::array<double, 2> p_world_m{};    //!< estimated target position [m]
  std::array<double, 2> v_world_m_s{};  //!< estimated target velocity [m/s]
  bool visible = false;                 //!< seen in the current camera frames
  bool operator==(const DownlinkTarget&) const = default;
};

//! One pattern detection the target filter accepted.
struct DownlinkDetection {
  int camera = 0;                     //!< camera id (perception configuration)
  double t_fc_s = 0;                  //!< image time, flight-controller clock [s]
  std::array<double, 2> p_world_m{};  //!< pattern centre, field frame [m]
  double confidence = 0;              //!< overlay agreement [1]
  bool tracking = false;              //!< found in tracking mode (window search)
  bool operator==(const DownlinkDetection&) const = default;
};

//! At most this many detections per message (the newest): a datagram stays small.
inline constexpr std::size_t kMaxDownlinkDetections = 16;

struct DownlinkMessage {
  std::string vehicle{};                        //!< vehicle id, e.g. "mav1"
  std::uint64_t seq = 0;                        //!< counts from 0 per sender
  double t_fc_s = 0;                            //!< flight-controller time of the sample [s]
  std::string mission_state{};                  //!< state-machine state name
  std::array<double, 3> p_world_m{};            //!< position estimate, field frame [m]
  std::array<double, 3> v_world_m_s{};          //!< velocity estimate [m/s]
  double yaw_rad = 0;                           //!< heading about +z from field x [rad]
  DownlinkSetpoint setpoint{};                  //!< last command to the flight controller
  std::optional<DownlinkTarget> target{};       //!< landing target estimate, when there is one
  std::vector<DownlinkDetection> detections{};  //!< accepted since the previous message
  std::optional<double> height_offset_m{};      //!< visual height correction added to the baro [m]
  std::vector<std::string> events{};            //!< mission events since the previous message

  bool operator==(const DownlinkMessage&) const = default;
};

//! The datagram for `message`.
std::string encode(const DownlinkMessage& message);

//! Decodes a datagram; nullopt with `error` naming the bad field when malformed.
std::optional<DownlinkMessage> decode_downlink(std::span<const std::uint8_t> datagram,
                                               std::string* error = nullptr);

}  // namespace firmware_bridge::telemetry
