#pragma once
// Simulated time, advanced in whole steps (an integer count of nanoseconds, so
// it never drifts and equal runs see equal stamps), and paced against the wall
// clock in realtime and scaled modes: after each advance the clock sleeps until
// wall_origin + t_sim / scale. It never skips simulated steps to catch up; a
// step that starts later than one step behind its wall time counts as an
// overrun and the lag is reported.

#include <cstdint>

#include "rig/clock/clock_mode.hpp"
#include "rig/clock/wall_clock.hpp"

namespace rig::clock {

class SimClock {
 public:
  //! `step_ns` > 0; `wall` must outlive the clock.
  SimClock(ClockMode mode, std::int64_t step_ns, WallClock& wall);

  //! Advances by one step, pacing if the mode says so; returns the new time [ns].
  std::int64_t advance();
  //! Simulated time [ns].
  std::int64_t now_ns() const { return steps_ * step_ns_; }
  //! Simulated time [s].
  double now_s() const { return static_cast<double>(now_ns()) * 1e-9; }
  std::int64_t steps() const { return steps_; }
  std::int64_t step_ns() const { return step_ns_; }
  const ClockMode& mode() const { return mode_; }
  WallClock& wall() { return wall_; }

  //! Re-anchors pacing at the current wall time (after a pause or a slow start).
  void restart_pacing();
  //! Steps that began more than a step behind their wall time.
  std::int64_t overruns() const { return overruns_; }
  //! Largest lag of the simulation behind its wall schedule [ns].
  std::int64_t max_lag_ns() const { return max_lag_ns_; }

 private:
  ClockMode mode_;
  std::int64_t step_ns_;
  WallClock& wall_;
  std::int64_t steps_ = 0;
  std::int64_t origin_wall_ns_ = 0;
  std::int64_t origin_sim_ns_ = 0;
  std::int64_t overruns_ = 0;
  std::int64_t max_lag_ns_ = 0;
};

}  // namespace rig::clock
