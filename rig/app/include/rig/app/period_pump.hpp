#pragma once
// The run's clock: one control period at a time, the physics steps of the
// period, the device outputs at its boundary, then either (lockstep) the wait
// for each autonomy's reply, bounded and counted by the barrier, or (paced)
// the wall clock, taking what the autonomies send meanwhile. It drives
// interfaces, so it is tested with fakes and no process.
//
// Lockstep contract (docs/architecture.md): the outputs stamped up to t are all
// on their wires (the FC broadcast last) before the rig waits; the reply of a
// MAV is the movement frame that ends its control step (ReplySource::take_reply);
// a reply that does not come within the timeout is a missed deadline.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "rig/clock/lockstep_barrier.hpp"

namespace rig::app {

//! What the pump advances: the world with its devices.
class PeriodWorld {
 public:
  virtual ~PeriodWorld() = default;
  //! One physics step, every device stepped after it.
  virtual void step() = 0;
  virtual std::int64_t now_ns() const = 0;
  //! The period boundary: every device's outputs due by `t_ns`.
  virtual void write_outputs(std::int64_t t_ns) = 0;
  //! Lockstep, after the replies: wait (bounded) for other parties (the base station).
  virtual void settle(std::int64_t t_ns, std::chrono::nanoseconds timeout) = 0;
  //! After the replies: every device's input.
  virtual void receive(std::int64_t t_ns) = 0;
};

//! One MAV's side of a period: its FC line and the process on its far end.
class ReplySource {
 public:
  virtual ~ReplySource() = default;
  //! The barrier's name for it (the MAV's id).
  virtual std::string name() const = 0;
  //! An autonomy the rig started answers on this line (else an external one may).
  virtual bool has_process() const = 0;
  //! Lockstep: takes bytes up to the period's reply; true when it came.
  virtual bool take_reply(std::int64_t t_ns) = 0;
  //! Paced: takes everything the far end sent.
  virtual void take_all(std::int64_t t_ns) = 0;
  //! Polls the process; false once it has ended.
  virtual bool alive() = 0;
};

struct PumpTiming {
  bool lockstep = true;
  double scale = 1.0;         //!< paced: simulated seconds per wall second
  int steps_per_period = 20;  //!< physics steps per control period
  std::chrono::nanoseconds reply_timeout{std::chrono::seconds(1)};         //!< lockstep wait, wall
  std::chrono::nanoseconds late_threshold{std::chrono::milliseconds(25)};  //!< paced
};

class PeriodPump {
 public:
  //! `stop` ends every wait early (a signal).
  PeriodPump(PumpTiming timing, PeriodWorld& world, std::vector<ReplySource*> sources,
             const std::atomic<bool>& stop);

  //! The paced clock's origin: simulated time 0 is now on the wall clock.
  void start_clock() { wall_start_ = std::chrono::steady_clock::now(); }
  //! Before time runs: waits up to `timeout` for the first reply of every autonomy
  //! (its handshake request). True if all came.
  bool wait_for_start(std::chrono::nanoseconds timeout);
  //! One period; returns its index (0, 1, ...).
  std::int64_t run_period();
  //! Shutdown: the world keeps running and its devices answering while `running()`,
  //! until `give_up` of wall time.
  void run_while(const std::function<bool()>& running, std::chrono::nanoseconds give_up);

  //! Paced: the rig ran further behind the wall clock than the threshold last period.
  const bool& late() const { return late_; }
  std::int64_t missed_deadlines() const { return barrier_.missed_deadlines(); }
  const clock::LockstepBarrier& barrier() const { return barrier_; }

 private:
  bool wait_for_replies(std::int64_t period, std::chrono::nanoseconds timeout);
  void pace(std::int64_t t_ns);
  void take_all(std::int64_t t_ns);
  void step_period();

  PumpTiming timing_;
  PeriodWorld& world_;
  std::vector<ReplySource*> sources_;
  std::vector<int> participants_;
  const std::atomic<bool>& stop_;
  clock::LockstepBarrier barrier_;
  std::int64_t period_ = 0;
  bool late_ = false;
  std::chrono::steady_clock::time_point wall_start_;
};

}  // namespace rig::app
