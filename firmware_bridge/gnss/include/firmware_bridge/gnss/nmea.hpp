#pragma once
// NMEA 0183 sentences of a u-blox-class receiver: encoders (used by the rig's
// emulator) and a byte-fed reader plus typed parsers (used by the driver).
//
// Sentence frame (ASCII, at most 82 characters including "$" and CR LF):
//
//   | "$" | talker (2) | type (3) | "," fields separated by "," | "*" | checksum (2 hex) | CR LF |
//
// The checksum is the XOR of every byte between "$" and "*" (exclusive), as two
// upper-case hexadecimal digits.
//
// Fields written (empty fields where a receiver without a fix leaves them empty):
//   GGA: time hhmmss.ss, lat ddmm.mmmmmmm, N/S, lon dddmm.mmmmmmm, E/W, quality (0 none,
//        1 GPS, 2 DGPS), satellites used, HDOP, altitude MSL, "M", geoid separation, "M",
//        age of corrections, station id
//   RMC: time, status A/V, lat, N/S, lon, E/W, speed [kn], course [deg true], date ddmmyy,
//        magnetic variation, E/W, mode (A autonomous, D differential, N no fix)
//   GSA: mode A, fix 1/2/3, 12 PRN fields, PDOP, HDOP, VDOP
//   VTG: course true, "T", course magnetic, "M", speed [kn], "N", speed [km/h], "K", mode
//   GSV: message count, message index, satellites in view, then up to 4 x (PRN,
//        elevation [deg], azimuth [deg], SNR [dB-Hz])
//
// Latitude and longitude carry seven decimals of minutes (0.2 mm), as u-blox's
// high-precision NMEA mode does, so the wire does not limit the rig's accuracy.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_bridge/gnss/fix.hpp"

namespace firmware_bridge::gnss {

//! Longest sentence accepted by the reader (the standard says 82; u-blox high
//! precision lines are longer, so we allow some slack).
inline constexpr std::size_t kNmeaMaxSentenceLength = 120;

//! XOR checksum of the bytes between "$" and "*".
std::uint8_t nmea_checksum(std::string_view body);
//! "$" + body + "*" + checksum + CR LF.
std::string nmea_frame(std::string_view body);

//! Encoders; `talker` is "GP" (GPS only) or "GN" (multi-constellation).
std::string encode_gga(const GnssFix& fix, std::string_view talker = "GP");
std::string encode_rmc(const GnssFix& fix, std::string_view talker = "GP");
std::string encode_gsa(const GnssFix& fix, std::string_view talker = "GP");
std::string encode_vtg(const GnssFix& fix, std::string_view talker = "GP");
//! One sentence per four satellites in view (at least one sentence).
std::vector<std::string> encode_gsv(const GnssFix& fix, std::string_view talker = "GP");

//! A checked sentence split into fields.
struct NmeaSentence {
  std::string talker;               //!< e.g. "GP"
  std::string type;                 //!< e.g. "GGA"
  std::vector<std::string> fields;  //!< fields after the address, may be empty strings
};

//! Outcome of one byte fed to the reader.
enum class NmeaReadStatus {
  kNeedMore,     //!< nothing complete yet
  kSentence,     //!< a checked sentence is available
  kBadChecksum,  //!< a sentence ended with a wrong checksum (dropped)
  kMalformed,    //!< no "*hh", bad characters or too long (dropped)
};

//! Assembles sentences from a byte stream. Bytes outside "$...\n" are ignored
//! (and counted by the caller if it wants). No I/O, no clock.
class NmeaSentenceReader {
 public:
  //! Feeds one byte; on kSentence the sentence is in `out`.
  NmeaReadStatus push(std::uint8_t byte, NmeaSentence& out);
  //! True while inside a sentence.
  bool in_sentence() const { return active_; }
  //! Forgets a partial sentence.
  void reset() {
    active_ = false;
    line_.clear();
  }

 private:
  NmeaReadStatus finish(NmeaSentence& out);
  bool active_ = false;
  std::string line_;
};

//! Time of day [ns since midnight UTC] as carried by GGA and RMC.
using TimeOfDayNs = std::int64_t;

struct NmeaGga {
  std::optional<TimeOfDayNs> time_of_day_ns;  //!< empty before the receiver knows time
  bool has_position = false;                  //!< lat/lon fields present
  double latitude_deg = 0.0;                  //!< [deg]
  double longitude_deg = 0.0;                 //!< [deg]
  int quality = 0;                            //!< 0 invalid, 1 GPS, 2 DGPS, ...
  int satellites_used = 0;                    //!< satellites in use
  std::optional<double> hdop;                 //!< horizontal DOP
  std::optional<double> altitude_msl_m;       //!< [m]
  std::optional<double> geoid_separation_m;   //!< [m]
};

struct NmeaRmc {
  std::optional<TimeOfDayNs> time_of_day_ns;  //!< time of day
  bool valid = false;                         //!< status "A"
  bool has_position = false;                  //!< lat/lon present
  double latitude_deg = 0.0;                  //!< [deg]
  double longitude_deg = 0.0;                 //!< [deg]
  std::optional<double> speed_m_s;            //!< ground speed [m/s]
  std::optional<double> course_deg;           //!< course over ground [deg true]
  std::optional<UtcFields> date;              //!< date (time fields zero)
  char mode = 'N';                            //!< NMEA 2.3 mode indicator
};

struct NmeaGsa {
  int fix_dimension = 1;            //!< 1 none, 2 2D, 3 3D
  std::vector<std::uint16_t> prns;  //!< PRNs used
  std::optional<double> pdop;       //!< position DOP
  std::optional<double> hdop;       //!< horizontal DOP
  std::optional<double> vdop;       //!< vertical DOP
};

struct NmeaVtg {
  std::optional<double> course_deg;  //!< course over ground [deg true]
  std::optional<double> speed_m_s;   //!< ground speed [m/s] (from the knots field)
  char mode = 'N';                   //!< mode indicator
};

struct NmeaGsv {
  int message_count = 0;                    //!< sentences in this GSV group
  int message_index = 0;                    //!< 1-based index of this sentence
  int satellites_in_view = 0;               //!< total in view
  std::vector<SatelliteInView> satellites;  //!< up to four
};

//! Typed parsers; nullopt when a field that must be there is missing or unparseable.
std::optional<NmeaGga> parse_gga(const NmeaSentence& s);
std::optional<NmeaRmc> parse_rmc(const NmeaSentence& s);
std::optional<NmeaGsa> parse_gsa(const NmeaSentence& s);
std::optional<NmeaVtg> parse_vtg(const NmeaSentence& s);
std::optional<NmeaGsv> parse_gsv(const NmeaSentence& s);

}  // namespace firmware_bridge::gnss
