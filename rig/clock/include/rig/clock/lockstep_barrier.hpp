#pragma once
// The lockstep contract's wait: after the rig has written every output of a
// control period (the FC broadcast last), it waits for each participant (one
// autonomy per MAV) to reply for that period, at most `timeout` of wall time.
// A participant that has not replied when the wait ends has missed a deadline;
// a reply for an older period arriving later is counted as late and otherwise
// ignored. mark_reply() may be called from any thread (socket readers).
//
//   LockstepBarrier barrier;
//   auto mav1 = barrier.add_participant("mav1");
//   barrier.begin_period(k);                 // outputs of period k written
//   ... reader thread: barrier.mark_reply(mav1, k);
//   auto r = barrier.wait(std::chrono::milliseconds(200));

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace rig::clock {

//! Counters of one participant.
struct ParticipantStats {
  std::string name;                   //!< participant name
  std::int64_t replies = 0;           //!< replies in time
  std::int64_t missed_deadlines = 0;  //!< periods whose wait ended without its reply
  std::int64_t late_replies = 0;      //!< replies for an earlier period
  std::int64_t bad_replies = 0;       //!< replies for a future period or an unknown id
  std::int64_t max_wait_ns = 0;       //!< longest wait for its reply [ns]
};

//! Outcome of one wait.
struct WaitResult {
  bool all_replied = false;    //!< every participant replied in time
  std::vector<int> missed;     //!< participants that missed this deadline
  std::int64_t waited_ns = 0;  //!< wall time spent waiting [ns]
};

class LockstepBarrier {
 public:
  //! Adds a participant (before the first period); returns its id.
  int add_participant(const std::string& name);
  //! Opens period `period` (increasing); replies for it count from now on.
  void begin_period(std::int64_t period);
  //! `participant` replied for `period`; thread-safe.
  void mark_reply(int participant, std::int64_t period);
  //! Waits until every participant replied for the open period, or `timeout` passed.
  WaitResult wait(std::chrono::nanoseconds timeout);
  //! Counters, by participant id.
  std::vector<ParticipantStats> stats() const;
  //! Sum of missed deadlines over all participants.
  std::int64_t missed_deadlines() const;

 private:
  mutable std::mutex mutex_;
  std::condition_variable replied_;
  std::vector<ParticipantStats> stats_;
  enum : std::uint8_t { kPending, kReplied, kMissed };
  std::vector<std::uint8_t> has_replied_;  // per participant, for the open period
  std::int64_t period_ = -1;
  int pending_ = 0;
  std::chrono::steady_clock::time_point opened_;
};

}  // namespace rig::clock
