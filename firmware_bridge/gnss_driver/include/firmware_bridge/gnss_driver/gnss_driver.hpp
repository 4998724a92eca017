#pragma once
// GNSS receiver driver (the base station's receiver; optional on the MAV): reads
// the NMEA and UBX stream of a serial port and hands typed fixes to a callback.
// It lives in firmware_bridge because two programs use it (the basestation and
// the autonomy, which keeps the name autonomy::drivers::GnssDriver). Corrupt and
// unknown input is counted in counters(), never thrown; the receiver is
// reported silent after no_data_timeout_s without a fix. The serial port
// reopens by itself after a hang-up.
// Parameters: models/devices/gnss_receiver.yaml.

#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "firmware_bridge/gnss/stream_decoder.hpp"
#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/framed_serial_reader.hpp"

namespace firmware_bridge::gnss_driver {

struct GnssDriverConfig {
  std::string port_path;             //!< tty of the receiver
  std::uint32_t baud_rate = 115200;  //!< line rate
  double no_data_timeout_s = 1.0;    //!< silent after this long without a fix [s]
  //! Which fixes to pass on: NMEA epochs, NAV-PVT, or both (a u-blox sends both).
  bool use_nmea = true;
  bool use_ubx = true;
  //! Reads models/devices/gnss_receiver.yaml for the port at `port_path`.
  static GnssDriverConfig load(const firmware_bridge::params::ParameterNode& node,
                               std::string port_path);
};

class GnssDriver {
 public:
  using FixCallback = std::function<void(const firmware_bridge::gnss::GnssFix&)>;
  using Clock = firmware_bridge::transport::Clock;

  GnssDriver(GnssDriverConfig config, FixCallback on_fix);
  ~GnssDriver();
  GnssDriver(const GnssDriver&) = delete;
  GnssDriver& operator=(const GnssDriver&) = delete;

  //! Opens the port (or keeps retrying while it is absent) and reads it from `loop`.
  void attach(firmware_bridge::transport::EventLoop& loop) { reader_.attach(loop); }
  void detach() { reader_.detach(); }

  //! Feeds bytes as if read at `now` (the attached port calls this; tests and replays may too).
  void on_bytes(std::span<const std::uint8_t> bytes, Clock::time_point now) {
    reader_.on_bytes(bytes, now);
  }
  //! A fix arrived within the timeout before `now`.
  bool receiving(Clock::time_point now) const { return reader_.receiving(now); }
  //! The latest fix passed on.
  const std::optional<firmware_bridge::gnss::GnssFix>& last_fix() const { return last_fix_; }
  const firmware_bridge::gnss::GnssDecoderCounters& counters() const { return decoder_.counters(); }
  const firmware_bridge::transport::SerialPortStats& port_stats() const {
    return reader_.port_stats();
  }

 private:
  std::size_t decode(std::span<const std::uint8_t> bytes);

  GnssDriverConfig config_;
  FixCallback on_fix_;
  firmware_bridge::gnss::GnssStreamDecoder decoder_;
  std::vector<firmware_bridge::gnss::GnssFix> scratch_;
  std::optional<firmware_bridge::gnss::GnssFix> last_fix_;
  firmware_bridge::transport::FramedSerialReader reader_;
};

}  // namespace firmware_bridge::gnss_driver
