#include "autonomy/drivers/dji_serial_port.hpp"

#include <poll.h>

#include <algorithm>
#include <system_error>
#include <thread>
#include <vector>

namespace autonomy::drivers {

DjiSerialPort::DjiSerialPort(firmware_bridge::transport::SerialPortConfig config)
    : port_(std::move(config)) {}

bool DjiSerialPort::open() {
  try {
    return port_.try_open();
  } catch (const std::exception&) {
    return false;  // e.g. the path exists but is not a tty (yet)
  }
}

PortIo DjiSerialPort::read(std::span<std::uint8_t> buffer) {
  if (!port_.is_open()) return {PortStatus::hung_up, 0};
  const std::size_t n = port_.read(buffer);
  if (n > 0) return {PortStatus::ok, n};
  // SerialPort closes itself when it sees the far end go away.
  return {port_.is_open() ? PortStatus::would_block : PortStatus::hung_up, 0};
}

PortIo DjiSerialPort::write(std::span<const std::uint8_t> bytes) {
  if (!port_.is_open()) return {PortStatus::hung_up, 0};
  if (!port_.write(bytes)) {
    return {port_.is_open() ? PortStatus::error : PortStatus::hung_up, 0};
  }
  return {PortStatus::ok, bytes.size()};  // what the kernel did not take is queued
}

void DjiSerialPort::wait(std::chrono::nanoseconds timeout) {
  wait_also(timeout, {});
}

bool DjiSerialPort::wait_also(std::chrono::nanoseconds timeout, std::span<const int> others) {
  if (port_.pending_write_bytes() > 0) port_.flush();
  const auto ms = std::chrono::ceil<std::chrono::milliseconds>(timeout).count();
  std::vector<pollfd> fds;
  if (port_.is_open()) fds.push_back({port_.fd(), POLLIN, 0});
  for (int fd : others) fds.push_back({fd, POLLIN, 0});
  if (fds.empty()) {
    std::this_thread::sleep_for(timeout);
    return false;
  }
  if (::poll(fds.data(), fds.size(), static_cast<int>(std::max<long long>(ms, 0))) <= 0)
    return false;
  const std::size_t first_other = port_.is_open() ? 1 : 0;
  return std::any_of(fds.begin() + static_cast<std::ptrdiff_t>(first_other), fds.end(),
                     [](const pollfd& p) { return p.revents != 0; });
}

std::chrono::nanoseconds DjiSerialPort::now() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::steady_clock::now().time_since_epoch());
}

bool DjiSerialPort::reopen() {
  port_.close();
  return open();
}

}  // namespace autonomy::drivers
