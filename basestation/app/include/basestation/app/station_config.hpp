#pragma once
// The base station's configuration: one YAML file naming its GNSS receiver (a
// serial device), its surveyed antenna position, the field frame it announces
// and where its corrections go, plus command-line flags that override single
// entries. Like the autonomy, it opens exactly what this names and never
// knows whether a rig or a real receiver and radio are on the other end.
//
//   station: base                                     # sender id in every message
//   models: /path/to/models                           # parameter files
//   gnss: {device: /dev/ttyUSB0, baud: 115200, messages: ubx}   # ubx | nmea
//   surveyed: {latitude_deg: 24.4534, longitude_deg: 54.3768, height_m: 6.5}  # antenna, ellipsoid
//   field: {latitude_deg: 24.4539, longitude_deg: 54.3773, height_m: 5, x_bearing_deg: 90}
//   corrections: udp:127.0.0.1:14560                  # destination of the 1 Hz broadcast

#include <cstdint>
#include <filesystem>
#include <string>

#include "firmware_bridge/gnss/geodetic.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace basestation::app {

//! Which of the receiver's two outputs the station averages (a u-blox sends both
//! every epoch; averaging both would count each epoch twice).
enum class GnssMessages : std::uint8_t { ubx, nmea };

struct StationConfig {
  std::string station = "base";                    //!< sender id
  std::filesystem::path models_dir{};              //!< models/
  std::string gnss_device{};                       //!< the receiver's tty
  std::uint32_t gnss_baud = 115200;                //!< its line rate
  GnssMessages gnss_messages = GnssMessages::ubx;  //!< what to average
  firmware_bridge::gnss::Geodetic surveyed{};      //!< surveyed antenna position (ellipsoid height)
  firmware_bridge::gnss::Geodetic field_origin{};  //!< the field centre
  double field_x_bearing_deg = 90;                 //!< bearing of field x [deg]
  std::string corrections{};                       //!< udp:HOST:PORT, where the broadcast goes
  bool verbose = false;                            //!< counters on stderr every status_log_period_s

  //! Loads and validates; throws firmware_bridge::params::ParameterError naming file, line, key.
  static StationConfig load(const std::filesystem::path& file);
  //! Checks cross-field rules after command-line overrides; throws std::invalid_argument.
  void validate() const;
};

//! The station's tunables, models/basestation/station.yaml.
struct StationParams {
  double averaging_window_s = 2.0;    //!< offset = mean over this much GNSS time [s]
  std::uint32_t min_fixes = 5;        //!< fixes before `correcting`
  double broadcast_period_s = 1.0;    //!< one message per this much GNSS time [s]
  double status_log_period_s = 10.0;  //!< counter line interval with --verbose [s]
  //! Reads models/basestation/station.yaml; throws ParameterError.
  static StationParams load(const std::filesystem::path& file);
};

}  // namespace basestation::app
