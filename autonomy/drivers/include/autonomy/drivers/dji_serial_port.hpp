#pragma once
// DjiPort over a real tty (USB-UART on the aircraft, the rig's pty symlink in
// CI), using firmware_bridge::transport::SerialPort: raw 8N1, non-blocking,
// partial writes buffered, hang-ups detected. wait() blocks in poll(2) on the
// descriptor; the clock is steady_clock.

#include <chrono>

#include "autonomy/drivers/dji_port.hpp"
#include "firmware_bridge/transport/serial_port.hpp"

namespace autonomy::drivers {

class DjiSerialPort : public DjiPort {
 public:
  //! Opens nothing yet; call open() or let the driver's ensure_connected() reopen.
  explicit DjiSerialPort(firmware_bridge::transport::SerialPortConfig config);
  //! Opens the device; false if it is absent.
  bool open();

  PortIo read(std::span<std::uint8_t> buffer) override;
  PortIo write(std::span<const std::uint8_t> bytes) override;
  void wait(std::chrono::nanoseconds timeout) override;
  bool wait_also(std::chrono::nanoseconds timeout, std::span<const int> others) override;
  std::chrono::nanoseconds now() const override;
  bool reopen() override;

  //! The underlying port (statistics).
  const firmware_bridge::transport::SerialPort& serial() const { return port_; }

 private:
  firmware_bridge::transport::SerialPort port_;
};

}  // namespace autonomy::drivers
