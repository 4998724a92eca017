#pragma once
// The wall clock as a narrow port, so pacing and jitter logic run against the
// real steady clock in the rig and against a manual clock in tests.

#include <cstdint>
#include <mutex>
#include <vector>

namespace rig::clock {

class WallClock {
 public:
  virtual ~WallClock() = default;
  //! Monotonic wall time [ns].
  virtual std::int64_t now_ns() = 0;
  //! Blocks until now_ns() >= `t_ns`.
  virtual void sleep_until_ns(std::int64_t t_ns) = 0;
};

//! std::chrono::steady_clock and std::this_thread::sleep_until.
class SteadyWallClock : public WallClock {
 public:
  std::int64_t now_ns() override;
  void sleep_until_ns(std::int64_t t_ns) override;
};

//! A clock that moves only when told: sleeping jumps to the wake-up time (and
//! adds the configured oversleep, to model a late wake-up).
class ManualWallClock : public WallClock {
 public:
  std::int64_t now_ns() override;
  void sleep_until_ns(std::int64_t t_ns) override;
  //! Moves time forward by `dt_ns` (work being done).
  void advance_ns(std::int64_t dt_ns);
  //! Each sleep wakes this much late.
  void set_oversleep_ns(std::int64_t ns);
  //! Number of sleeps that actually waited.
  int sleeps() const;

 private:
  mutable std::mutex mutex_;
  std::int64_t now_ = 0;
  std::int64_t oversleep_ = 0;
  int sleeps_ = 0;
};

}  // namespace rig::clock
