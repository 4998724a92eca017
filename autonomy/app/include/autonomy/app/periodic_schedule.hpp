#pragma once
// Periodic work of the onboard program, keyed on flight-controller time, not
// on a count of steps: a scenario with another control period keeps the same
// rates. Time is cut into windows of a task's period, counted from the start
// of the first control period; a task runs once per window, on the control
// step that opens the window (logs: the first step of each second) or on the
// one that closes it (the downlink message: the last step of each 0.2 s, so it
// carries the whole window). A window whose step was lost runs on the next step.
//
//   control periods   |0 |1 |2 |..|9 |10|..|19|20|      (0.02 s)
//   0.2 s opening      x              x              x
//   0.2 s closing                   x              x

#include <cstdint>
#include <filesystem>
#include <optional>

#include "autonomy/app/step_trigger.hpp"

namespace autonomy::app {

class PeriodicTask {
 public:
  enum class Edge { opening, closing };

  //! Throws std::invalid_argument for a period that is not positive.
  PeriodicTask(double period_s, Edge edge);
  //! True if the task runs in control period `p`; windows start at `origin_s` [s].
  bool due(const ControlPeriod& p, double origin_s);
  double period_s() const { return period_s_; }

 private:
  double period_s_;
  Edge edge_;
  std::int64_t windows_done_ = 0;  // windows this task has run for
};

//! Periods of the onboard program's periodic work (models/autonomy/onboard.yaml, schedule).
struct ScheduleParams {
  double downlink_period_s = 0.2;     //!< one downlink message per window, at its close [s]
  double status_log_period_s = 1.0;   //!< --verbose state and position line [s]
  double summary_log_period_s = 5.0;  //!< payload-node and perception counters [s]
  static ScheduleParams load(const std::filesystem::path& onboard_yaml);
};

//! What is due in one control step.
struct DueWork {
  bool downlink = false;     //!< send a downlink message
  bool status_log = false;   //!< log state and position (with --verbose)
  bool summary_log = false;  //!< log the payload node's and perception's counters
};

//! The onboard program's periodic work; windows start with the first step's period.
class OnboardSchedule {
 public:
  explicit OnboardSchedule(const ScheduleParams& params);
  //! Call once per control step (every step that sends a mission command).
  DueWork step(const ControlPeriod& p);

 private:
  std::optional<double> origin_s_;
  PeriodicTask downlink_, status_log_, summary_log_;
};

}  // namespace autonomy::app
