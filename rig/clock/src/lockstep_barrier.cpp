#include "rig/clock/lockstep_barrier.hpp"

#include <algorithm>
#include <stdexcept>

namespace rig::clock {

int LockstepBarrier::add_participant(const std::string& name) {
  std::lock_guard<std::mutex> lock(mutex_);
  stats_.push_back({name});
  has_replied_.push_back(kPending);
  return static_cast<int>(stats_.size() - 1);
}

void LockstepBarrier::begin_period(std::int64_t period) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (period <= period_) throw std::invalid_argument("lockstep barrier: periods must increase");
  period_ = period;
  std::fill(has_replied_.begin(), has_replied_.end(), kPending);
  pending_ = static_cast<int>(has_replied_.size());
  opened_ = std::chrono::steady_clock::now();
}

void LockstepBarrier::mark_reply(int participant, std::int64_t period) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (participant < 0 || participant >= static_cast<int>(stats_.size())) return;  // unknown id
  ParticipantStats& s = stats_[static_cast<std::size_t>(participant)];
  if (period < period_) {
    ++s.late_replies;
    return;
  }
  if (period > period_) {
    ++s.bad_replies;
    return;
  }
  auto& state = has_replied_[static_cast<std::size_t>(participant)];
  if (state == kMissed) {
    ++s.late_replies;  // after its deadline was counted
    return;
  }
  if (state == kReplied) return;  // duplicate
  state = kReplied;
  ++s.replies;
  const auto waited = std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now() - opened_)
                          .count();
  s.max_wait_ns = std::max<std::int64_t>(s.max_wait_ns, waited);
  if (--pending_ == 0) replied_.notify_all();
}

WaitResult LockstepBarrier::wait(std::chrono::nanoseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  const auto start = std::chrono::steady_clock::now();
  replied_.wait_until(lock, start + timeout, [this] { return pending_ == 0; });
  WaitResult r;
  r.waited_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start)
          .count();
  r.all_replied = pending_ == 0;
  for (std::size_t i = 0; i < has_replied_.size(); ++i) {
    if (has_replied_[i] == kPending) {
      r.missed.push_back(static_cast<int>(i));
      ++stats_[i].missed_deadlines;
      has_replied_[i] = kMissed;  // counted once; a reply after this is late
    }
  }
  pending_ = 0;
  return r;
}

std::vector<ParticipantStats> LockstepBarrier::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::int64_t LockstepBarrier::missed_deadlines() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::int64_t n = 0;
  for (const auto& s : stats_) n += s.missed_deadlines;
  return n;
}

}  // namespace rig::clock
