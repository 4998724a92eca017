#pragma once
// The base station's GNSS correction broadcast (1 Hz, UDP): the field frame
// (origin at the field centre, bearing of field x) and how far the base
// station's averaged GNSS fix lies from its surveyed position. Every receiver
// in the arena shares most of that error (the atmosphere), so a MAV subtracts
// the offset from its own GNSS position. One JSON object per datagram, like
// the downlink; declared once here and used by the basestation (sender), the
// rig's radio relay and the autonomy (receiver). docs/protocols/gnss-correction.md.
//
//   {"type": "gnss_correction", "version": 1, "station": "base", "seq": 17,
//    "t_utc_s": 1489838417.0,            // UTC of the newest fix in the average (sample time)
//    "status": "correcting",             // surveying | correcting | no_fix
//    "field": {"latitude_deg": 24.4, "longitude_deg": 54.4, "height_m": 5.0,
//              "x_bearing_deg": 90.0},
//    "surveyed": {"latitude_deg": 24.4, "longitude_deg": 54.4, "height_m": 6.5},
//    "offset_ned_m": [1.2, -0.4, 2.0],   // averaged fix minus surveyed; only when correcting
//    "fixes": 10, "window_s": 2.0}       // fixes in the average and its length
//
// Decoding checks every field's type and tells which one was wrong; a datagram
// that does not decode is counted by the receiver, never trusted.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace firmware_bridge::telemetry {

inline constexpr int kGnssCorrectionVersion = 1;

//! What the base station can say about its fix.
enum class CorrectionStatus : std::uint8_t {
  surveying,   //!< receiving fixes, not yet enough for an average
  correcting,  //!< offset_ned_m is valid
  no_fix,      //!< the receiver reports no position (outage)
};

std::string_view to_string(CorrectionStatus status);

//! A geodetic position with the bearing of the field's x axis (the field frame).
struct CorrectionField {
  double latitude_deg = 0;   //!< field centre, WGS84 [deg]
  double longitude_deg = 0;  //!< [deg]
  double height_m = 0;       //!< above the ellipsoid [m]
  double x_bearing_deg = 0;  //!< compass bearing of field x, clockwise from north [deg]
  bool operator==(const CorrectionField&) const = default;
};

struct CorrectionPosition {
  double latitude_deg = 0;   //!< WGS84 [deg]
  double longitude_deg = 0;  //!< [deg]
  double height_m = 0;       //!< above the ellipsoid [m]
  bool operator==(const CorrectionPosition&) const = default;
};

struct GnssCorrectionMessage {
  std::string station{};  //!< sender id, e.g. "base"
  std::uint64_t seq = 0;  //!< counts from 0 per sender
  double t_utc_s = 0;     //!< UTC of the newest fix used [s since 1970]
  CorrectionStatus status = CorrectionStatus::surveying;  //!< see CorrectionStatus
  CorrectionField field{};                                //!< the field frame
  CorrectionPosition surveyed{};                        //!< the station's surveyed antenna position
  std::optional<std::array<double, 3>> offset_ned_m{};  //!< fix minus surveyed [m, NED]
  std::uint32_t fixes = 0;                              //!< fixes in the average
  double window_s = 0;                                  //!< length of the averaging window [s]

  bool operator==(const GnssCorrectionMessage&) const = default;
};

//! The datagram for `message` (offset_ned_m is written only when present).
std::string encode(const GnssCorrectionMessage& message);

//! Decodes a datagram; nullopt with `error` naming the bad field when malformed.
//! A `correcting` message must carry offset_ned_m.
std::optional<GnssCorrectionMessage> decode_gnss_correction(std::span<const std::uint8_t> datagram,
                                                            std::string* error = nullptr);

}  // namespace firmware_bridge::telemetry
