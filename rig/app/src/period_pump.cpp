#include "rig/app/period_pump.hpp"

#include <cmath>
#include <thread>

namespace rig::app {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

PeriodPump::PeriodPump(PumpTiming timing, PeriodWorld& world, std::vector<ReplySource*> sources,
                       const std::atomic<bool>& stop)
    : timing_(timing),
      world_(world),
      sources_(std::move(sources)),
      stop_(stop),
      wall_start_(Clock::now()) {
  for (std::size_t i = 0; i < sources_.size(); ++i)
    participants_.push_back(barrier_.add_participant(sources_[i]->name()));
}

bool PeriodPump::wait_for_start(std::chrono::nanoseconds timeout) {
  return wait_for_replies(0, timeout);
}

void PeriodPump::step_period() {
  for (int i = 0; i < timing_.steps_per_period; ++i) world_.step();
}

std::int64_t PeriodPump::run_period() {
  step_period();
  const std::int64_t t_ns = world_.now_ns();
  world_.write_outputs(t_ns);
  if (timing_.lockstep) {
    wait_for_replies(period_ + 1, timing_.reply_timeout);
    world_.settle(t_ns, timing_.reply_timeout);
  } else {
    pace(t_ns);
  }
  world_.receive(t_ns);
  return period_++;
}

// Each source that has a process replies once per period; one that has ended
// no longer holds the period up, one without a process is not waited for. What the barrier counts
// as missed is what did not come before the timeout.
bool PeriodPump::wait_for_replies(std::int64_t period, std::chrono::nanoseconds timeout) {
  barrier_.begin_period(period);
  const auto deadline = Clock::now() + timeout;
  const std::int64_t t_ns = world_.now_ns();
  std::vector<bool> replied(sources_.size(), false);
  bool all = false;
  while (!stop_) {
    all = true;
    for (std::size_t i = 0; i < sources_.size(); ++i) {
      ReplySource& s = *sources_[i];
      if (replied[i]) continue;
      if (!s.has_process()) {
        // Nothing was started to answer (an external onboard PC, start_autonomy: false):
        // not a deadline it could miss.
        barrier_.mark_reply(participants_[i], period);
        replied[i] = true;
        continue;
      }
      if (s.take_reply(t_ns)) {
        replied[i] = true;
        barrier_.mark_reply(participants_[i], period);
      } else if (s.alive()) {
        all = false;  // alive and not answered yet
      }
    }
    if (all || Clock::now() >= deadline) break;
    std::this_thread::sleep_for(50us);
  }
  barrier_.wait(0ns);  // closes the period; counts the missed deadlines
  return all;
}

void PeriodPump::take_all(std::int64_t t_ns) {
  for (ReplySource* s : sources_) s->take_all(t_ns);
}

// Paced: follow the wall clock, taking what the far ends send meanwhile (at
// least once a period, however late the rig runs). A rig behind the wall clock
// drops exposures rather than slow the world down: a real camera does not stop
// time while it is read out.
void PeriodPump::pace(std::int64_t t_ns) {
  const auto due = wall_start_ + std::chrono::nanoseconds(std::llround(t_ns / timing_.scale));
  take_all(t_ns);
  while (Clock::now() < due) {
    std::this_thread::sleep_for(200us);
    take_all(t_ns);
  }
  late_ = Clock::now() - due > timing_.late_threshold;
  for (ReplySource* s : sources_) {
    if (s->has_process()) s->alive();
  }
}

void PeriodPump::run_while(const std::function<bool()>& running, std::chrono::nanoseconds give_up) {
  const auto end = Clock::now() + give_up;
  while (running() && Clock::now() < end) {
    step_period();
    world_.write_outputs(world_.now_ns());
    take_all(world_.now_ns());
    std::this_thread::sleep_for(2ms);
  }
}

}  // namespace rig::app
