// Periodic work by flight-controller time: the same steps as the step counts it
// replaced at 50 Hz (downlink on the last step of every ten, logs on the first
// of every 50 and 250), the same times at 100 Hz, and a lost step made up once.
#include "autonomy/app/periodic_schedule.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace autonomy::app {
namespace {

namespace dji = firmware_bridge::dji;

const std::filesystem::path kOnboard =
    std::filesystem::path(HILRIG_TEST_SOURCE_DIR) / "models/autonomy/onboard.yaml";

TEST(PeriodicSchedule, ParametersComeFromTheOnboardFile) {
  const auto p = ScheduleParams::load(kOnboard);
  EXPECT_DOUBLE_EQ(p.downlink_period_s, 0.2);
  EXPECT_DOUBLE_EQ(p.status_log_period_s, 1.0);
  EXPECT_DOUBLE_EQ(p.summary_log_period_s, 5.0);
  EXPECT_THROW(PeriodicTask(0.0, PeriodicTask::Edge::opening), std::invalid_argument);
}

TEST(PeriodicSchedule, FiftyHertzMatchesTheStepCountsItReplaced) {
  const StepTrigger trigger(dji::ControlTiming::from_rates(100, 0.02));
  OnboardSchedule schedule(ScheduleParams::load(kOnboard));
  const std::uint32_t first = 12'345;  // the FC had run a while before the first step
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const auto due = schedule.step(trigger.period(first + static_cast<std::uint32_t>(k)));
    ASSERT_EQ(due.downlink, (k + 1) % 10 == 0) << "step " << k;
    ASSERT_EQ(due.status_log, k % 50 == 0) << "step " << k;
    ASSERT_EQ(due.summary_log, k % 250 == 0) << "step " << k;
  }
}

// The FC times [s] of the downlink messages and log lines over `n` steps.
struct DueTimes {
  std::vector<double> downlink, status, summary;
};
DueTimes due_times(double control_period_s, std::uint32_t first, int n) {
  const StepTrigger trigger(dji::ControlTiming::from_rates(100, control_period_s));
  OnboardSchedule schedule(ScheduleParams::load(kOnboard));
  DueTimes t;
  for (int k = 0; k < n; ++k) {
    const auto p = trigger.period(first + static_cast<std::uint32_t>(k));
    const auto due = schedule.step(p);
    if (due.downlink) t.downlink.push_back(p.end_s);
    if (due.status_log) t.status.push_back(p.start_s);
    if (due.summary_log) t.summary.push_back(p.start_s);
  }
  return t;
}

void expect_same_times(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9) << i;
}

TEST(PeriodicSchedule, HundredHertzKeepsTheTimes) {
  // The same stretch of FC time, 10.2 s to 22.2 s, at 50 and at 100 Hz.
  const auto t50 = due_times(0.02, 510, 600);
  const auto t100 = due_times(0.01, 1020, 1200);
  EXPECT_EQ(t50.downlink.size(), 60u);  // 5 Hz
  EXPECT_NEAR(t50.downlink.front(), 10.4, 1e-9);
  expect_same_times(t50.downlink, t100.downlink);
  expect_same_times(t50.status, t100.status);
  expect_same_times(t50.summary, t100.summary);
  EXPECT_EQ(t100.summary.size(), 3u);  // 10.2, 15.2, 20.2
}

TEST(PeriodicSchedule, AWindowWhoseStepWasLostRunsOnTheNextStepOnce) {
  const StepTrigger trigger(dji::ControlTiming::from_rates(100, 0.02));
  PeriodicTask downlink(0.2, PeriodicTask::Edge::closing);
  PeriodicTask status(1.0, PeriodicTask::Edge::opening);
  const double origin = trigger.period(0).start_s;
  std::vector<std::uint32_t> sent, logged;
  for (std::uint32_t k = 0; k < 120; ++k) {
    if (k == 9 || k == 50 || k == 51) continue;  // steps lost
    if (downlink.due(trigger.period(k), origin)) sent.push_back(k);
    if (status.due(trigger.period(k), origin)) logged.push_back(k);
  }
  EXPECT_EQ(sent, (std::vector<std::uint32_t>{10, 19, 29, 39, 49, 59, 69, 79, 89, 99, 109, 119}));
  EXPECT_EQ(logged, (std::vector<std::uint32_t>{0, 52, 100}));
}

}  // namespace
}  // namespace autonomy::app
