#pragma once
// One control period of the rig, by the lockstep contract of the architecture:
//   1. open the period on the barrier (replies for it count from now),
//   2. step the physics and write every device output stamped in (t - P, t]
//      once simulated time reaches its stamp, in schedule order (the FC
//      broadcast, ranked last, closes the period),
//   3. lockstep: wait for each participant's reply, at most reply_timeout of
//      wall time; a miss is counted, the run goes on.
// In realtime and scaled modes the clock paces each step against the wall
// clock, nothing waits for replies, and the wall time of every output feeds
// the jitter meter (p50/p99/max of each device's period).
//
//   ControlLoop loop(clock, schedule, &barrier, {20'000'000, std::chrono::milliseconds(200)});
//   loop.step_physics = [&] { world.step(); };
//   loop.emit = [&](const DueOutput& o) { devices[o.device]->write(o.stamp_ns); };
//   while (...) loop.run_period();

#include <chrono>
#include <cstdint>
#include <functional>
#include <vector>

#include "rig/clock/jitter_meter.hpp"
#include "rig/clock/lockstep_barrier.hpp"
#include "rig/clock/output_schedule.hpp"
#include "rig/clock/sim_clock.hpp"

namespace rig::clock {

struct ControlLoopConfig {
  std::int64_t control_period_ns = 20'000'000;  //!< 50 Hz control period [ns]
  std::chrono::nanoseconds reply_timeout{std::chrono::milliseconds(200)};  //!< bounded wait
};

//! What happened in one period.
struct PeriodReport {
  std::int64_t period = 0;  //!< index (the period closes at (period + 1) * P)
  int outputs = 0;          //!< outputs written
  WaitResult wait;          //!< lockstep wait (empty when not waited)
};

class ControlLoop {
 public:
  //! `barrier` may be null (no participants). The clock's step must divide the period.
  ControlLoop(SimClock& clock, const OutputSchedule& schedule, LockstepBarrier* barrier,
              ControlLoopConfig config);

  //! Advances the world by one clock step (the clock is advanced by the loop).
  std::function<void()> step_physics;
  //! Writes one output.
  std::function<void(const DueOutput&)> emit;

  //! Runs the next control period.
  PeriodReport run_period();
  //! Periods run.
  std::int64_t periods() const { return period_; }
  //! Output-period jitter per device (recorded in paced modes).
  const JitterMeter& jitter() const { return jitter_; }

 private:
  void step();

  SimClock& clock_;
  const OutputSchedule& schedule_;
  LockstepBarrier* barrier_;
  ControlLoopConfig config_;
  JitterMeter jitter_;
  std::vector<DueOutput> due_;
  std::int64_t period_ = 0;
};

}  // namespace rig::clock
