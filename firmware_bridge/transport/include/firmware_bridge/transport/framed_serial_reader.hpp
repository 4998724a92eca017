#pragma once
// The transport half of a driver for a serial device that sends frames (a GNSS
// receiver, the foot-switch bridge): the port at its line rate (reopening by
// itself after a hang-up, see SerialPort), the device's decoder fed every byte
// read, and the time after which the device is reported as having no data.
// A driver is its decoder plus what it keeps of the frames:
//
//   FramedSerialReader reader_{{path, baud}, timeout_s,
//                              [this](auto bytes) { return decode(bytes); }};
//   reader_.attach(loop);                     // reads from the loop from now on
//   reader_.receiving(Clock::now());          // a frame within the timeout?

#include <cstddef>
#include <functional>
#include <optional>
#include <span>

#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/serial_port.hpp"

namespace firmware_bridge::transport {

class FramedSerialReader {
 public:
  //! Decodes bytes; returns how many frames they completed that count as data.
  using Decode = std::function<std::size_t(std::span<const std::uint8_t> bytes)>;

  //! `no_data_timeout_s`: silent after this long without a frame [s].
  FramedSerialReader(SerialPortConfig port, double no_data_timeout_s, Decode decode);
  ~FramedSerialReader();
  FramedSerialReader(const FramedSerialReader&) = delete;
  FramedSerialReader& operator=(const FramedSerialReader&) = delete;

  //! Opens the port (or keeps retrying while it is absent) and reads it from `loop`.
  void attach(EventLoop& loop);
  void detach();
  //! Attached: reads what the tty holds now (SerialPort::drain).
  void drain() { port_.drain(); }
  //! Decodes bytes as if read at `now` (the attached port calls this; tests and replays may too).
  void on_bytes(std::span<const std::uint8_t> bytes, Clock::time_point now);
  //! A frame arrived within the timeout before `now`.
  bool receiving(Clock::time_point now) const;
  //! When the last frame arrived; none before the first.
  const std::optional<Clock::time_point>& last_frame_time() const { return last_frame_time_; }
  const SerialPortStats& port_stats() const { return port_.stats(); }

 private:
  double no_data_timeout_s_;
  Decode decode_;
  SerialPort port_;
  std::optional<Clock::time_point> last_frame_time_;
};

}  // namespace firmware_bridge::transport
