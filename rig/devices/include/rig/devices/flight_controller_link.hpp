#pragma once
// Binds the emulated N1 to one of the rig's virtual serial devices (a pty pair
// published under a stable symlink, the autonomy's end). The caller owns the
// clock. Two ways to drive it:
//
// Wall-clock bench (one call does everything):
//   VirtualSerialDevice device({.link_path = run / "devices/mav1/fc"});
//   FlightControllerLink link(emulator, device);
//   every 1 ms: vehicle.step(dt); link.service(sim_ns, ShaperClock::now());
//
// A run on simulated time (rig run, rig serve), in the period order of
// rig/app/device.hpp: step() every physics step, write_outputs() at the period
// boundary (the broadcast closes the period), then take the driver's bytes:
// take_all() on a paced clock, take_reply() in lockstep.
//
// Lockstep replies. Until the autonomy's first movement frame (the handshake),
// each request it waits on is the period's reply; once its control loop
// streams (start_streaming()), only the movement frame that ends each step is,
// and requests inside a step are answered within the period. Every ACK goes
// out at once: before the first broadcast the driver times its requests on the
// local clock, so an ACK held back for a period of physics could time out under
// load and be asked for again. Which period each frame lands in must not depend
// on how many bytes one read returns, so the emulator takes bytes up to the
// period's reply and no further.

#include <array>
#include <cstdint>
#include <deque>
#include <vector>

#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "rig/devices/flight_controller_emulator.hpp"

namespace rig::devices {

class FlightControllerLink {
 public:
  //! Both must outlive the link; the device must not be attached to a loop.
  //! `period_ns`: the control period, how far ahead bytes may cross the line while
  //! simulated time stands still in lockstep.
  FlightControllerLink(FlightControllerEmulator& emulator,
                       firmware_bridge::transport::VirtualSerialDevice& device,
                       std::int64_t period_ns = 20'000'000);

  //! Wall-clock use: driver bytes in, emulator step, due outputs out.
  void service(std::int64_t sim_ns, firmware_bridge::transport::ShaperClock::time_point now);

  //! Simulated time: emulator step at `t_ns`, due outputs onto the line.
  void step(std::int64_t t_ns);
  //! At the period boundary: what has crossed the line by `t_ns` to the pty.
  void write_outputs(std::int64_t t_ns);
  //! Paced clock: every byte the driver sent, to the emulator at `t_ns`. True if any.
  bool take_all(std::int64_t t_ns);
  //! Lockstep: bytes up to the period's reply, answering requests at once; true
  //! when the reply came.
  bool take_reply(std::int64_t t_ns);
  //! The handshake is over: from now on only movement frames are replies.
  void start_streaming() { streaming_ = true; }

  //! Bytes moved each way so far.
  std::uint64_t bytes_in() const { return bytes_in_; }
  std::uint64_t bytes_out() const { return bytes_out_; }

 private:
  void read_line(std::int64_t t_ns);
  std::uint64_t replies() const;
  std::uint64_t acks() const;
  void answer_now(std::int64_t t_ns);

  FlightControllerEmulator& emulator_;
  firmware_bridge::transport::VirtualSerialDevice& device_;
  std::int64_t period_ns_;
  std::array<std::uint8_t, 4096> buffer_{};
  std::vector<TimedBytes> out_;
  std::deque<std::uint8_t> inbox_;  // read from the line, not yet given to the emulator
  bool streaming_ = false;
  std::uint64_t bytes_in_ = 0;
  std::uint64_t bytes_out_ = 0;
};

}  // namespace rig::devices
