#pragma once
// Foot-switch bridge driver: reads the Arduino Nano's frames from a serial port
// and reports the eight switch states; counts corrupt frames and lost
// sequence numbers; reports the bridge silent after no_data_timeout_s.
// Protocol: docs/protocols/foot-switch-bridge.md. Parameters:
// models/devices/foot_switch_bridge.yaml.

#include <functional>
#include <optional>
#include <span>
#include <string>

#include "firmware_bridge/footswitch/footswitch_codec.hpp"
#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/framed_serial_reader.hpp"

namespace autonomy::drivers {

struct FootSwitchDriverConfig {
  std::string port_path;             //!< tty of the bridge
  std::uint32_t baud_rate = 115200;  //!< line rate
  double no_data_timeout_s = 0.2;    //!< silent after this long without a frame [s]
  static FootSwitchDriverConfig load(const firmware_bridge::params::ParameterNode& node,
                                     std::string port_path);
};

class FootSwitchDriver {
 public:
  using ReportCallback = std::function<void(const firmware_bridge::footswitch::SwitchReport&)>;
  using Clock = firmware_bridge::transport::Clock;

  FootSwitchDriver(FootSwitchDriverConfig config, ReportCallback on_report);
  ~FootSwitchDriver();
  FootSwitchDriver(const FootSwitchDriver&) = delete;
  FootSwitchDriver& operator=(const FootSwitchDriver&) = delete;

  void attach(firmware_bridge::transport::EventLoop& loop) { reader_.attach(loop); }
  void detach() { reader_.detach(); }
  //! Takes every byte the bridge has sent so far (SerialPort::drain): called
  //! after the FC broadcast that closes a period, it sees every report written
  //! before that broadcast, however late the kernel moved it.
  void read_now() { reader_.drain(); }
  //! Feeds bytes as if read at `now`.
  void on_bytes(std::span<const std::uint8_t> bytes, Clock::time_point now) {
    reader_.on_bytes(bytes, now);
  }
  //! A frame arrived within the timeout before `now`.
  bool receiving(Clock::time_point now) const { return reader_.receiving(now); }
  //! Latest switch bits (bit i = switch i closed); empty before the first frame.
  std::optional<std::uint8_t> switches() const { return switches_; }
  //! Number of closed switches in the latest report.
  int closed_count() const;
  const firmware_bridge::footswitch::DecoderCounters& counters() const {
    return decoder_.counters();
  }
  const firmware_bridge::transport::SerialPortStats& port_stats() const {
    return reader_.port_stats();
  }

 private:
  std::size_t decode(std::span<const std::uint8_t> bytes);

  FootSwitchDriverConfig config_;
  ReportCallback on_report_;
  firmware_bridge::footswitch::Decoder decoder_;
  std::optional<std::uint8_t> switches_;
  firmware_bridge::transport::FramedSerialReader reader_;
};

}  // namespace autonomy::drivers
