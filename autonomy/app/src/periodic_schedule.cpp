#include "autonomy/app/periodic_schedule.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::app {

namespace {
// Period boundaries are whole ticks; this absorbs the rounding of their quotient.
constexpr double kWindowTolerance = 1e-6;
}  // namespace

PeriodicTask::PeriodicTask(double period_s, Edge edge) : period_s_(period_s), edge_(edge) {
  if (!(period_s > 0))
    throw std::invalid_argument("periodic task: period " + std::to_string(period_s) + " s");
}

bool PeriodicTask::due(const ControlPeriod& p, double origin_s) {
  // Opening: the windows begun by the start of this period; closing: those ended by its end.
  const double t_s = edge_ == Edge::opening ? p.start_s : p.end_s;
  const auto windows =
      static_cast<std::int64_t>(std::floor((t_s - origin_s) / period_s_ + kWindowTolerance)) +
      (edge_ == Edge::opening ? 1 : 0);
  if (windows <= windows_done_) return false;
  windows_done_ = windows;
  return true;
}

ScheduleParams ScheduleParams::load(const std::filesystem::path& onboard_yaml) {
  const auto node =
      firmware_bridge::params::ParameterNode::load_file(onboard_yaml).child("schedule");
  ScheduleParams p;
  p.downlink_period_s = node.number("downlink_period_s");
  p.status_log_period_s = node.number("status_log_period_s");
  p.summary_log_period_s = node.number("summary_log_period_s");
  return p;
}

OnboardSchedule::OnboardSchedule(const ScheduleParams& params)
    : downlink_(params.downlink_period_s, PeriodicTask::Edge::closing),
      status_log_(params.status_log_period_s, PeriodicTask::Edge::opening),
      summary_log_(params.summary_log_period_s, PeriodicTask::Edge::opening) {}

DueWork OnboardSchedule::step(const ControlPeriod& p) {
  if (!origin_s_) origin_s_ = p.start_s;
  DueWork due;
  due.downlink = downlink_.due(p, *origin_s_);
  due.status_log = status_log_.due(p, *origin_s_);
  due.summary_log = summary_log_.due(p, *origin_s_);
  return due;
}

}  // namespace autonomy::app
