#pragma once
// The autonomy's clock is the flight controller's broadcast time, as on the
// aircraft: every timeout and period is measured on it. This port decorator
// gives the DJI driver that clock: the time of the last broadcast, running on
// with the local monotonic clock only once broadcasts have been silent for
// longer than `hold_s` (so a silent flight controller still times out, while
// a rig in lockstep that pauses between periods does not make time pass).
// Before the first broadcast it is the local monotonic clock.

#include <chrono>
#include <functional>
#include <optional>
#include <vector>

#include "autonomy/drivers/dji_port.hpp"

namespace autonomy::app {

class FcClockPort : public drivers::DjiPort {
 public:
  FcClockPort(drivers::DjiPort& inner, std::chrono::nanoseconds hold);

  //! A broadcast stamped `fc_time` arrived now.
  void on_fc_time(std::chrono::nanoseconds fc_time);

  drivers::PortIo read(std::span<std::uint8_t> buffer) override { return inner_.read(buffer); }
  drivers::PortIo write(std::span<const std::uint8_t> bytes) override {
    return inner_.write(bytes);
  }
  //! Waits for the flight controller; meanwhile serves the side devices (see serve_while_waiting).
  void wait(std::chrono::nanoseconds timeout) override;
  //! While waiting, whenever one of `fds()` is readable, call `serve()`: cameras
  //! keep being read even while the driver blocks on a request (a rig in
  //! lockstep may be delivering a frame before it can answer).
  void serve_while_waiting(std::function<std::vector<int>()> fds, std::function<void()> serve) {
    side_fds_ = std::move(fds);
    serve_side_ = std::move(serve);
  }
  std::chrono::nanoseconds now() const override;
  bool reopen() override { return inner_.reopen(); }

 private:
  drivers::DjiPort& inner_;
  std::chrono::nanoseconds hold_;
  std::optional<std::chrono::nanoseconds> fc_time_;
  std::chrono::nanoseconds local_at_fc_time_{};
  std::chrono::nanoseconds offset_{};
  std::function<std::vector<int>()> side_fds_;
  std::function<void()> serve_side_;  // keeps now() monotonic across the switch to FC time
};

}  // namespace autonomy::app
