// The control timing from data (firmware_bridge/dji/timing.hpp and the
// flight-controller parameters) and which broadcast starts a control step, at
// the 50 Hz default and at 100 Hz, with lost broadcasts.
#include "autonomy/app/step_trigger.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace autonomy::app {
namespace {

namespace dji = firmware_bridge::dji;
using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;

const std::filesystem::path kFc =
    std::filesystem::path(HILRIG_TEST_SOURCE_DIR) / "models/devices/flight_controller.yaml";

drivers::DjiDriverConfig repository_driver() {
  drivers::DjiDriverConfig d;
  d.load_timing(ParameterNode::load_file(kFc).child("driver"));
  return d;
}

// The periods whose steps fall due for broadcasts at `ticks`, in order.
std::vector<std::uint32_t> steps_for(StepTrigger& trigger,
                                     const std::vector<std::uint32_t>& ticks) {
  std::vector<std::uint32_t> periods;
  for (const auto t : ticks) {
    if (const auto p = trigger.on_broadcast(t)) periods.push_back(p->index);
  }
  return periods;
}

TEST(ControlTiming, TicksFromTheRates) {
  const auto t50 = dji::ControlTiming::from_rates(100, 0.02);
  EXPECT_EQ(t50.ticks_per_broadcast, 4u);
  EXPECT_EQ(t50.ticks_per_period, 8u);
  EXPECT_DOUBLE_EQ(t50.control_period_s(), 0.02);
  const auto t100 = dji::ControlTiming::from_rates(100, 0.01);
  EXPECT_EQ(t100.ticks_per_period, 4u);
  const auto slow = dji::ControlTiming::from_rates(50, 0.1);
  EXPECT_EQ(slow.ticks_per_broadcast, 8u);
  EXPECT_EQ(slow.ticks_per_period, 40u);
  EXPECT_THROW(dji::ControlTiming::from_rates(0, 0.02), std::invalid_argument);     // off
  EXPECT_THROW(dji::ControlTiming::from_rates(30, 0.02), std::invalid_argument);    // no code
  EXPECT_THROW(dji::ControlTiming::from_rates(100, 0.015), std::invalid_argument);  // 1.5 frames
  EXPECT_THROW(dji::ControlTiming::from_rates(50, 0.01), std::invalid_argument);    // under one
  EXPECT_THROW(dji::ControlTiming::from_rates(100, 0.0), std::invalid_argument);
}

TEST(ControlTiming, SecondsOfATimeStamp) {
  EXPECT_DOUBLE_EQ(dji::seconds({400, 0, 0}), 1.0);
  EXPECT_DOUBLE_EQ(dji::seconds({1, 500'000, 0}), 0.0030);
  EXPECT_EQ(dji::kNsPerTick, 2'500'000);
}

TEST(ControlTiming, FromTheFlightControllerParameters) {
  const auto fc = ParameterNode::load_file(kFc);
  const auto driver = repository_driver();
  const auto t = control_timing(fc, driver, std::nullopt);  // 100 Hz time item, 0.02 s
  EXPECT_EQ(t.ticks_per_broadcast, 4u);
  EXPECT_EQ(t.ticks_per_period, 8u);
  EXPECT_EQ(control_timing(fc, driver, 0.01).ticks_per_period, 4u);
  auto keep = driver;
  keep.frequency_codes[0] = static_cast<std::uint8_t>(dji::FrequencyCode::keep);
  EXPECT_EQ(control_timing(fc, keep, std::nullopt).ticks_per_broadcast, 4u);  // the default
  auto fifty = driver;
  fifty.frequency_codes[0] = static_cast<std::uint8_t>(dji::FrequencyCode::hz50);
  EXPECT_EQ(control_timing(fc, fifty, std::nullopt).ticks_per_broadcast, 8u);
  EXPECT_THROW(control_timing(fc, fifty, 0.01), ParameterError);
  EXPECT_THROW(control_timing(fc, driver, 0.025), ParameterError);
}

TEST(StepTrigger, FiftyHertzStepsOnTheSecondBroadcastOfEachPeriod) {
  StepTrigger trigger(dji::ControlTiming::from_rates(100, 0.02));
  EXPECT_FALSE(trigger.last_period());
  EXPECT_FALSE(trigger.on_broadcast(800));  // opens period 100
  const auto p = trigger.on_broadcast(804);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->index, 100u);
  EXPECT_DOUBLE_EQ(p->start_s, 2.0);
  EXPECT_DOUBLE_EQ(p->end_s, 2.02);
  EXPECT_EQ(trigger.last_period(), 100u);
  EXPECT_EQ(steps_for(trigger, {808, 812, 816, 820}), (std::vector<std::uint32_t>{101, 102}));
  EXPECT_FALSE(trigger.on_broadcast(820));  // a repeat
  EXPECT_FALSE(trigger.on_broadcast(812));  // out of order
}

TEST(StepTrigger, HundredHertzStepsOnEveryBroadcast) {
  StepTrigger trigger(dji::ControlTiming::from_rates(100, 0.01));
  EXPECT_EQ(steps_for(trigger, {0, 4, 8, 12}), (std::vector<std::uint32_t>{0, 1, 2, 3}));
  const auto p = trigger.period(3);
  EXPECT_DOUBLE_EQ(p.start_s, 0.03);
  EXPECT_DOUBLE_EQ(p.end_s, 0.04);
}

TEST(StepTrigger, ALostClosingBroadcastCostsLatencyNotAStep) {
  StepTrigger trigger(dji::ControlTiming::from_rates(100, 0.02));
  // 12 (closing period 1) is lost: the first broadcast of period 2 stands in for it,
  // and period 2 still gets its own step on 20.
  EXPECT_EQ(steps_for(trigger, {0, 4, 8, 16, 20, 24, 28}), (std::vector<std::uint32_t>{0, 2, 3}));
  // Only a gap of more than one period counts as lost: 16 came after period 0's step.
  StepTrigger late(dji::ControlTiming::from_rates(100, 0.02));
  EXPECT_EQ(steps_for(late, {4, 16, 20}), (std::vector<std::uint32_t>{0, 2}));
}

}  // namespace
}  // namespace autonomy::app
