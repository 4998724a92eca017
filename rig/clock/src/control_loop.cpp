#include "rig/clock/control_loop.hpp"

#include <stdexcept>

namespace rig::clock {

ControlLoop::ControlLoop(SimClock& clock, const OutputSchedule& schedule, LockstepBarrier* barrier,
                         ControlLoopConfig config)
    : clock_(clock), schedule_(schedule), barrier_(barrier), config_(config) {
  if (config_.control_period_ns <= 0 || config_.control_period_ns % clock_.step_ns() != 0) {
    throw std::invalid_argument("control loop: the period must be a positive multiple of the step");
  }
  for (int i = 0; i < schedule_.devices(); ++i) {
    jitter_.add_device(schedule_.name(i), schedule_.period_ns(i));
  }
}

void ControlLoop::step() {
  if (step_physics) step_physics();
  clock_.advance();
}

PeriodReport ControlLoop::run_period() {
  PeriodReport r;
  r.period = period_;
  const std::int64_t from = period_ * config_.control_period_ns;
  const std::int64_t to = from + config_.control_period_ns;
  if (barrier_ != nullptr) barrier_->begin_period(period_);
  due_.clear();
  schedule_.due(from, to, due_);
  for (const DueOutput& o : due_) {
    while (clock_.now_ns() < o.stamp_ns) step();
    if (emit) emit(o);
    if (clock_.mode().paced()) jitter_.record(o.device, clock_.wall().now_ns());
    ++r.outputs;
  }
  while (clock_.now_ns() < to) step();
  if (barrier_ != nullptr && !clock_.mode().paced()) r.wait = barrier_->wait(config_.reply_timeout);
  ++period_;
  return r;
}

}  // namespace rig::clock
