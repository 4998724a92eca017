#pragma once
// The base-station program: reads its GNSS receiver (firmware_bridge's
// GnssDriver on a serial port), averages the fixes against its surveyed
// position (CorrectionAverager) and broadcasts one GnssCorrectionMessage per
// broadcast period of GNSS time over UDP. The broadcast is driven by the
// receiver's epochs, not by a wall-clock timer: the first fix of each period
// sends the message, so a rig in lockstep sees the same messages for the same
// fixes however fast it runs, and a silent receiver means no broadcast (the
// MAVs' stale timeout then drops the correction).
// Wire input never crashes it: bad NMEA/UBX is counted by the driver.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "basestation/app/correction_averager.hpp"
#include "basestation/app/station_config.hpp"
#include "firmware_bridge/gnss_driver/gnss_driver.hpp"
#include "firmware_bridge/telemetry/gnss_correction.hpp"
#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"

namespace basestation::app {

struct StationCounters {
  std::uint64_t broadcasts = 0;     //!< datagrams sent
  std::uint64_t send_failures = 0;  //!< refused by the kernel (no route, full buffer)
};

class StationApp {
 public:
  //! Loads models/basestation/station.yaml and the receiver's parameters; throws ParameterError.
  explicit StationApp(StationConfig config);
  ~StationApp();
  StationApp(const StationApp&) = delete;
  StationApp& operator=(const StationApp&) = delete;

  //! Runs until a stop is requested; returns the exit code (0).
  int run();
  //! Async-signal-safe: asks run() to stop.
  static void request_stop() { stop_requested_ = true; }

  //! One fix from the receiver (the driver calls this; tests may too).
  void on_fix(const firmware_bridge::gnss::GnssFix& fix);
  //! The message the station would send now.
  firmware_bridge::telemetry::GnssCorrectionMessage message() const;
  const CorrectionAverager& averager() const { return averager_; }
  const StationCounters& counters() const { return counters_; }
  //! One line of counters, for logs.
  std::string summary() const;

 private:
  void broadcast();
  void check_receiver();
  void log(const std::string& line) const;

  StationConfig config_;
  StationParams params_;
  firmware_bridge::transport::EventLoop loop_;
  firmware_bridge::gnss_driver::GnssDriver driver_;
  CorrectionAverager averager_;
  firmware_bridge::transport::UdpEndpoint socket_;
  firmware_bridge::transport::UdpAddress destination_;
  std::optional<std::int64_t> last_period_;  // broadcast period of the last message
  std::uint64_t seq_ = 0;
  StationCounters counters_;
  firmware_bridge::telemetry::CorrectionStatus last_status_ =
      firmware_bridge::telemetry::CorrectionStatus::surveying;
  bool receiving_ = false;
  static std::atomic<bool> stop_requested_;
};

}  // namespace basestation::app
