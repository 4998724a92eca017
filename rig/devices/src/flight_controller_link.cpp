#include "rig/devices/flight_controller_link.hpp"

namespace rig::devices {

FlightControllerLink::FlightControllerLink(FlightControllerEmulator& emulator,
                                           firmware_bridge::transport::VirtualSerialDevice& device)
    : emulator_(emulator), device_(device) {}

void FlightControllerLink::service(std::int64_t sim_ns,
                                   firmware_bridge::transport::ShaperClock::time_point now) {
  for (;;) {
    const std::size_t n = device_.receive(buffer_, now);
    if (n == 0) break;
    bytes_in_ += n;
    emulator_.receive(std::span<const std::uint8_t>(buffer_.data(), n), sim_ns);
  }
  emulator_.step(sim_ns);
  out_.clear();
  emulator_.pop_due(sim_ns, out_);
  for (const auto& o : out_) {
    bytes_out_ += o.bytes.size();
    device_.send(o.bytes, now);
  }
  device_.service(now);  // write what has crossed the line to the pty
}

}  // namespace rig::devices
