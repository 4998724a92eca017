#include "rig/devices/flight_controller_link.hpp"

namespace rig::devices {

using firmware_bridge::transport::ShaperClock;

using firmware_bridge::transport::sim_time_point;

FlightControllerLink::FlightControllerLink(FlightControllerEmulator& emulator,
                                           firmware_bridge::transport::VirtualSerialDevice& device,
                                           std::int64_t period_ns)
    : emulator_(emulator), device_(device), period_ns_(period_ns) {}

void FlightControllerLink::service(std::int64_t sim_ns, ShaperClock::time_point now) {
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

void FlightControllerLink::step(std::int64_t t_ns) {
  emulator_.step(t_ns);
  out_.clear();
  emulator_.pop_due(t_ns, out_);
  for (const auto& o : out_) {
    bytes_out_ += o.bytes.size();
    device_.send(o.bytes, sim_time_point(o.t_ns));
  }
}

void FlightControllerLink::write_outputs(std::int64_t t_ns) {
  device_.service(sim_time_point(t_ns));
}

// Simulated time stands still while the rig waits for a reply; the bytes the
// autonomy sends meanwhile cross the line within the coming period (the line
// rate still bounds how many), and the emulator sees them at t.
void FlightControllerLink::read_line(std::int64_t t_ns) {
  for (;;) {
    const std::size_t n =
        device_.receive(buffer_, sim_time_point(t_ns), sim_time_point(t_ns + period_ns_));
    if (n == 0) break;
    bytes_in_ += n;
    inbox_.insert(inbox_.end(), buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(n));
  }
}

bool FlightControllerLink::take_all(std::int64_t t_ns) {
  read_line(t_ns);
  const std::vector<std::uint8_t> all(inbox_.begin(), inbox_.end());
  inbox_.clear();
  emulator_.receive(all, t_ns);
  return !all.empty();
}

std::uint64_t FlightControllerLink::replies() const {
  const auto& c = emulator_.counters();
  const std::uint64_t movement = c.movement_accepted + c.movement_ignored;
  return streaming_ ? movement : movement + c.acks_sent;
}

std::uint64_t FlightControllerLink::acks() const {
  return emulator_.counters().acks_sent + emulator_.counters().acks_resent;
}

// Sends what the emulator has answered so far without waiting for the next
// physics step: the requester blocks on it while simulated time stands still.
void FlightControllerLink::answer_now(std::int64_t t_ns) {
  const std::int64_t horizon_ns = t_ns + period_ns_;
  out_.clear();
  emulator_.pop_due(horizon_ns, out_);
  if (out_.empty()) return;
  for (const auto& o : out_) {
    bytes_out_ += o.bytes.size();
    device_.send(o.bytes, sim_time_point(t_ns));
  }
  device_.flush_to_driver(sim_time_point(horizon_ns));
}

bool FlightControllerLink::take_reply(std::int64_t t_ns) {
  read_line(t_ns);
  const std::uint64_t before = replies();
  std::uint64_t acks_answered = acks();
  while (!inbox_.empty() && replies() == before) {
    const std::uint8_t byte = inbox_.front();
    inbox_.pop_front();
    emulator_.receive(std::span(&byte, 1), t_ns);
    if (acks() != acks_answered) {
      answer_now(t_ns);
      acks_answered = acks();
    }
  }
  return replies() != before;
}

}  // namespace rig::devices
