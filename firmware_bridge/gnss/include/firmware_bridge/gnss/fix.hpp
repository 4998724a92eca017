#pragma once
// A GNSS fix as a receiver reports it: the common currency of the NMEA and UBX
// codecs, the rig's receiver emulator and the autonomy's driver.

#include <array>
#include <cstdint>
#include <vector>

namespace firmware_bridge::gnss {

//! Fix type with UBX NAV-PVT numbering (NMEA GSA uses 1 = none, 2 = 2D, 3 = 3D).
enum class FixType : std::uint8_t {
  kNoFix = 0,
  kDeadReckoning = 1,
  kFix2D = 2,
  kFix3D = 3,
  kGnssDeadReckoning = 4,
  kTimeOnly = 5,
};

//! Where a decoded fix came from.
enum class FixSource : std::uint8_t { kNmea, kUbx };

//! One satellite in view (for GSV).
struct SatelliteInView {
  std::uint16_t prn = 0;           //!< PRN / satellite number
  std::int16_t elevation_deg = 0;  //!< elevation [deg], 0..90
  std::uint16_t azimuth_deg = 0;   //!< azimuth [deg], 0..359
  std::int16_t snr_dbhz = -1;      //!< C/N0 [dB-Hz]; -1 when not tracked
};

//! Calendar UTC time split into fields, as both wire formats carry it.
struct UtcFields {
  int year = 1970;              //!< e.g. 2017
  int month = 1;                //!< 1..12
  int day = 1;                  //!< 1..31
  int hour = 0;                 //!< 0..23
  int minute = 0;               //!< 0..59
  int second = 0;               //!< 0..60
  std::int64_t nanosecond = 0;  //!< 0..999'999'999
};

//! Nanoseconds since the Unix epoch to calendar fields.
UtcFields utc_fields_from_unix_ns(std::int64_t unix_ns);
//! Calendar fields to nanoseconds since the Unix epoch.
std::int64_t unix_ns_from_utc_fields(const UtcFields& f);
//! GPS time of week [ms] for a UTC instant, with `leap_seconds` GPS-UTC offset.
std::uint32_t gps_time_of_week_ms(std::int64_t unix_ns, int leap_seconds);

//! A position/velocity/time solution.
struct GnssFix {
  FixType fix_type = FixType::kNoFix;    //!< solution kind
  bool differential = false;             //!< corrections applied (GGA quality 2)
  double latitude_deg = 0.0;             //!< WGS84 latitude [deg], north positive
  double longitude_deg = 0.0;            //!< WGS84 longitude [deg], east positive
  double altitude_msl_m = 0.0;           //!< height above mean sea level [m]
  double geoid_separation_m = 0.0;       //!< ellipsoid minus MSL [m]
  double vel_north_m_s = 0.0;            //!< velocity north [m/s]
  double vel_east_m_s = 0.0;             //!< velocity east [m/s]
  double vel_down_m_s = 0.0;             //!< velocity down [m/s]
  int satellites_used = 0;               //!< satellites in the solution
  double pdop = 99.99;                   //!< position dilution of precision
  double hdop = 99.99;                   //!< horizontal dilution of precision
  double vdop = 99.99;                   //!< vertical dilution of precision
  double horizontal_accuracy_m = 0.0;    //!< 1-sigma horizontal accuracy estimate [m]
  double vertical_accuracy_m = 0.0;      //!< 1-sigma vertical accuracy estimate [m]
  double speed_accuracy_m_s = 0.0;       //!< 1-sigma speed accuracy estimate [m/s]
  std::int64_t utc_time_ns = 0;          //!< UTC time of the solution [ns since Unix epoch]
  bool time_valid = false;               //!< date and time are known
  std::vector<std::uint16_t> used_prns;  //!< PRNs used (GSA, at most 12 are sent)
  std::vector<SatelliteInView> in_view;  //!< satellites in view (GSV)
  FixSource source = FixSource::kNmea;   //!< which message produced this fix (decoders)

  //! Ground speed [m/s].
  double ground_speed_m_s() const;
  //! Course over ground [deg], 0..360, clockwise from north.
  double course_deg() const;
};

}  // namespace firmware_bridge::gnss
