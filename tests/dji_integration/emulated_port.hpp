#pragma once
// A DjiPort on a virtual clock wired straight to the emulated N1 and a
// kinematic vehicle: wait() advances simulated time in 1 ms steps (vehicle,
// emulator, outputs due), read() hands out at most `read_chunk` bytes at a
// time, and a hang-up can be injected. No wall clock, fully deterministic.

#include <chrono>
#include <deque>
#include <vector>

#include "../rig_devices_fc/fc_harness.hpp"
#include "autonomy/drivers/dji_port.hpp"

namespace dji_integration {

using autonomy::drivers::PortIo;
using autonomy::drivers::PortStatus;

class EmulatedPort : public autonomy::drivers::DjiPort {
 public:
  explicit EmulatedPort(rig::devices::testing::FcHarness& h) : h_(h) {}

  std::size_t read_chunk = 7;  //!< bytes per read, as PX4's tests do
  bool hung = false;           //!< read/write report a hang-up
  bool reopen_ok = true;       //!< reopen() succeeds
  int reopens = 0;             //!< reopen() calls

  PortIo read(std::span<std::uint8_t> buffer) override {
    if (hung) return {PortStatus::hung_up, 0};
    if (rx_.empty()) return {PortStatus::would_block, 0};
    const std::size_t n = std::min({buffer.size(), read_chunk, rx_.size()});
    for (std::size_t i = 0; i < n; ++i) {
      buffer[i] = rx_.front();
      rx_.pop_front();
    }
    return {PortStatus::ok, n};
  }
  PortIo write(std::span<const std::uint8_t> bytes) override {
    if (hung) return {PortStatus::hung_up, 0};
    h_.fc.receive(bytes, h_.t_ns);
    return {PortStatus::ok, bytes.size()};
  }
  void wait(std::chrono::nanoseconds timeout) override {
    const std::int64_t end = h_.t_ns + std::max<std::int64_t>(timeout.count(), 1);
    while (h_.t_ns < end && rx_.empty()) step_1ms();
  }
  std::chrono::nanoseconds now() const override { return std::chrono::nanoseconds(h_.t_ns); }
  bool reopen() override {
    ++reopens;
    if (!reopen_ok) return false;
    hung = false;
    rx_.clear();
    return true;
  }

  //! Advances simulated time by 1 ms.
  void step_1ms() {
    h_.t_ns += 1'000'000;
    h_.vehicle.step(1e-3);
    h_.fc.step(h_.t_ns);
    out_.clear();
    h_.fc.pop_due(h_.t_ns, out_);
    for (const auto& o : out_) {
      if (!hung) rx_.insert(rx_.end(), o.bytes.begin(), o.bytes.end());
    }
  }

 private:
  rig::devices::testing::FcHarness& h_;
  std::deque<std::uint8_t> rx_;
  std::vector<rig::devices::TimedBytes> out_;
};

}  // namespace dji_integration
