#pragma once
// Binds the emulated N1 to one of the rig's virtual serial devices (a pty pair
// published under a stable symlink, the autonomy's end). The caller owns the
// clock: each service() call moves the driver's bytes into the emulator at
// simulated time sim_ns, advances the emulator, and puts its due outputs on
// the line, which the device paces at the UART rate on `now`.
//
//   VirtualSerialDevice device({.link_path = run / "devices/mav1/fc"});
//   FlightControllerLink link(emulator, device);
//   every 1 ms: vehicle.step(dt); link.service(sim_ns, ShaperClock::now());

#include <array>
#include <cstdint>
#include <vector>

#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "rig/devices/flight_controller_emulator.hpp"

namespace rig::devices {

class FlightControllerLink {
 public:
  //! Both must outlive the link; the device must not be attached to a loop.
  FlightControllerLink(FlightControllerEmulator& emulator,
                       firmware_bridge::transport::VirtualSerialDevice& device);
  //! Driver bytes in, emulator step, due outputs out.
  void service(std::int64_t sim_ns, firmware_bridge::transport::ShaperClock::time_point now);
  //! Bytes moved each way so far.
  std::uint64_t bytes_in() const { return bytes_in_; }
  std::uint64_t bytes_out() const { return bytes_out_; }

 private:
  FlightControllerEmulator& emulator_;
  firmware_bridge::transport::VirtualSerialDevice& device_;
  std::array<std::uint8_t, 4096> buffer_{};
  std::vector<TimedBytes> out_;
  std::uint64_t bytes_in_ = 0;
  std::uint64_t bytes_out_ = 0;
};

}  // namespace rig::devices
