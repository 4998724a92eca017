// A fault asked for while a run goes on (FaultInjector::inject, the live
// view's rig.inject_fault): validated exactly as a scenario's entry (the same
// messages for a bad kind, key or device), refused when its device is not in
// the run, started at the step it arrives in when it names no start, and then
// acting like a scheduled one: here a wind gust whose profile is checked
// against the 1-cos formula, and the start and end events at the right times.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fault_test_support.hpp"

namespace rig::faults {
namespace {

using firmware_bridge::params::ParameterError;
using test::no_heights;
using test::scenario_of;

struct WindRun {
  scenario::Scenario scenario = scenario_of("");
  world::WorldParams params = [] {
    auto p = world::WorldParams::load_default((test::source_dir() / "models").string());
    p.wind.steady_world_m_s = {0.0, 0.0, 0.0};
    p.wind.gust_std_horizontal_m_s = 0.0;
    p.wind.gust_std_vertical_m_s = 0.0;
    return p;
  }();
  world::WindModel wind{params.wind, 1};
  FaultInjector injector{FaultSchedule::load(scenario)};
  WindRun() { injector.add_wind(wind); }
  void step_to(double t_s) {
    wind.step(1e-3);
    injector.step(t_s, no_heights());
  }
};

std::string refusal(FaultInjector& injector, const scenario::Scenario& s, const std::string& text) {
  try {
    injector.inject(text, "rig.inject_fault request", s, 3.0);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

TEST(FaultInject, AnEntryWithoutAStartActsFromTheStepItArrivesIn) {
  WindRun run;
  std::vector<FaultEvent> events;
  run.injector.schedule().add_event_listener([&](const FaultEvent& e) { events.push_back(e); });
  for (int k = 1; k <= 2000; ++k) run.step_to(k * 1e-3);
  ASSERT_EQ(run.injector.inject(R"({"device": "world/wind", "kind": "wind_gust",
                                    "duration_s": 2.0, "gust_world_m_s": [0, 4, 0],
                                    "rise_time_s": 1.0})",
                                "rig.inject_fault request", run.scenario, 2.0),
            0u);
  std::vector<std::pair<double, double>> wind_y;  // (t, wind y) after the call
  for (int k = 2001; k <= 5000; ++k) {
    run.step_to(k * 1e-3);
    wind_y.emplace_back(k * 1e-3, run.wind.wind_world_m_s().y());
  }
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].phase, FaultPhase::start);
  EXPECT_NEAR(events[0].t_s, 2.001, 1e-9);  // the first step after it arrived
  EXPECT_EQ(events[1].phase, FaultPhase::end);
  EXPECT_NEAR(events[1].t_s, 4.0, 1.5e-3);
  // From the time it was asked for (its at_s), as a scheduled gust from its at_s:
  // 4 m/s * (1 - cos(pi * since / 1 s)) / 2 while it rises, then held, then gone.
  for (const auto& [t, y] : wind_y) {
    const double since = t - 2.0;
    if (std::abs(since) < 1.5e-3 || std::abs(since - 2.0) < 1.5e-3) continue;  // the edges
    const double expect = since < 0     ? 0.0
                          : since < 1.0 ? 2.0 * (1 - std::cos(std::numbers::pi * since))
                          : since < 2.0 ? 4.0
                                        : 0.0;
    ASSERT_NEAR(y, expect, 1e-9) << t;
  }
}

TEST(FaultInject, AnEntryWithAStartWaitsForIt) {
  WindRun run;
  run.injector.inject(
      "{device: world/wind, kind: wind_gust, at_s: 4.0, duration_s: 1, "
      "gust_world_m_s: [1, 0, 0], rise_time_s: 0.5}",
      "request", run.scenario, 1.0);
  for (int k = 1; k <= 3999; ++k) run.step_to(k * 1e-3);
  EXPECT_TRUE(run.injector.schedule().history().empty());
  run.step_to(4.0);
  ASSERT_EQ(run.injector.schedule().history().size(), 1u);
}

TEST(FaultInject, IsRefusedWithTheMessagesOfAScenarioEntry) {
  WindRun run;
  const auto& s = run.scenario;
  auto& i = run.injector;
  // What the scenario loader says for the same mistakes, with the request as the file.
  EXPECT_NE(refusal(i, s, R"({"device":"mav1/gnss","kind":"gnss_melt"})").find("kind"),
            std::string::npos);
  EXPECT_NE(
      refusal(i, s, R"({"device":"mav1/gnss","kind":"gnss_outage","stregth":1})").find("stregth"),
      std::string::npos);
  EXPECT_NE(refusal(i, s, R"({"device":"mav7/gnss","kind":"gnss_outage"})").find("mav7"),
            std::string::npos);
  EXPECT_NE(refusal(i, s, R"({"device":"world/wind","kind":"wind_gust","rise_time_s":1})")
                .find("gust_world_m_s"),
            std::string::npos);
  EXPECT_NE(refusal(i, s, R"({"kind":"wind_gust"})").find("device"), std::string::npos);
  EXPECT_NE(refusal(i, s, "[1, 2]").find("one fault entry"), std::string::npos);
  EXPECT_NE(refusal(i, s, "{not: [json").find("rig.inject_fault request"), std::string::npos);
  // Valid, but this run emulates no GNSS receiver for mav1.
  EXPECT_NE(refusal(i, s, R"({"device":"mav1/gnss","kind":"gnss_outage","duration_s":1})")
                .find("not emulated"),
            std::string::npos);
  EXPECT_TRUE(i.schedule().faults().empty());  // nothing refused was added
}

}  // namespace
}  // namespace rig::faults
