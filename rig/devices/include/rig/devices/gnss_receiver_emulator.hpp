#pragma once
// Emulated u-blox-class GNSS receiver: turns the caller's fix into the bytes a
// receiver sends each epoch (NMEA RMC, VTG, GGA, GSA, GSV and UBX NAV-PVT, in
// u-blox order), at its navigation rate on the caller's clock. The caller owns
// the line (a transport::VirtualSerialDevice on a pty in the rig).
//
// Try it against gpsd (the integration test does exactly this):
//   ctest --test-dir build -R GpsdReadsTheEmulatedReceiver --output-on-failure
// Parameters: models/devices/gnss_receiver.yaml.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware_bridge/gnss/fix.hpp"
#include "firmware_bridge/gnss/geodetic.hpp"
#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/sensors/gnss_error.hpp"

namespace rig::devices {

struct GnssReceiverConfig {
  double rate_hz = 5.0;              //!< navigation epochs per second
  std::uint32_t baud_rate = 115200;  //!< line rate
  bool output_nmea = true;           //!< NMEA sentences every epoch
  bool output_ubx = true;            //!< NAV-PVT every epoch
  std::string talker = "GP";         //!< NMEA talker id
  int leap_seconds = 18;             //!< GPS - UTC [s]
  //! Reads models/devices/gnss_receiver.yaml.
  static GnssReceiverConfig load(const firmware_bridge::params::ParameterNode& node);
};

class GnssReceiverEmulator {
 public:
  explicit GnssReceiverEmulator(GnssReceiverConfig config);

  //! The bytes of one epoch for `fix` (pure).
  std::vector<std::uint8_t> make_epoch(const firmware_bridge::gnss::GnssFix& fix) const;
  //! Rate-limited: at most one epoch per 1/rate_hz of `t_s` (the caller's clock [s]);
  //! returns the epoch's bytes when one is due.
  std::optional<std::vector<std::uint8_t>> update(double t_s,
                                                  const firmware_bridge::gnss::GnssFix& fix);
  //! Epochs made by update() so far.
  std::uint64_t epochs() const { return epochs_; }
  const GnssReceiverConfig& config() const { return config_; }

 private:
  GnssReceiverConfig config_;
  std::optional<double> next_epoch_s_;
  std::uint64_t epochs_ = 0;
};

//! The fix a receiver reports for a measurement of the error model, in an arena
//! whose NED origin is `frame`, at UTC `utc_time_ns`.
firmware_bridge::gnss::GnssFix gnss_fix_from_measurement(
    const rig::sensors::GnssMeasurement& m, const firmware_bridge::gnss::LocalTangentFrame& frame,
    double geoid_separation_m, std::int64_t utc_time_ns);

}  // namespace rig::devices
