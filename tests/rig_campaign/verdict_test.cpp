// Verdicts from result.json and run.json, and the Wilson score interval
// against published values (R binom::binom.confint(method = "wilson")).
#include "rig/campaign/verdict.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace {

using rig::campaign::Expectation;
using rig::campaign::judge_run;
using rig::campaign::RunSpec;
using rig::campaign::wilson_interval;

TEST(Wilson, MatchesPublishedIntervals) {
  struct Case {
    int x, n;
    double lo, hi;
  };
  for (const Case c : {Case{8, 10, 0.4901625, 0.9433178}, Case{5, 10, 0.2365931, 0.7634069},
                       Case{0, 10, 0.0, 0.2775328}, Case{10, 10, 0.7224672, 1.0},
                       Case{1, 20, 0.0088814, 0.2361311}}) {
    const auto i = wilson_interval(c.x, c.n);
    EXPECT_NEAR(i.lo, c.lo, 5e-7) << c.x << "/" << c.n;
    EXPECT_NEAR(i.hi, c.hi, 5e-7) << c.x << "/" << c.n;
  }
  // Exactly, not within rounding (a plot's error bar of rate - lo must not be negative).
  for (int n : {1, 6, 7, 13, 200}) {
    EXPECT_EQ(wilson_interval(0, n).lo, 0.0) << n;
    EXPECT_EQ(wilson_interval(n, n).hi, 1.0) << n;
  }
  const auto none = wilson_interval(0, 0);
  EXPECT_EQ(none.lo, 0.0);
  EXPECT_EQ(none.hi, 1.0);
}

RunSpec expecting(Expectation e) {
  RunSpec r;
  r.expect = e;
  r.ceiling_m = 20.0;
  return r;
}

TEST(Verdict, OutcomesMeetTheirExpectations) {
  const nlohmann::json rec = {{"exit", "exited with code 0"}, {"max_height_m", 8.2}};
  const nlohmann::json landed = {{"outcome", "landed"}, {"touchdown_offset_m", 0.2}};
  const nlohmann::json crashed = {{"outcome", "crashed"}};
  const nlohmann::json timeout = {{"outcome", "timeout"}};
  EXPECT_TRUE(judge_run(expecting(Expectation::landed), landed, rec).passed);
  EXPECT_FALSE(judge_run(expecting(Expectation::landed), timeout, rec).passed);
  EXPECT_TRUE(judge_run(expecting(Expectation::survived), timeout, rec).passed);
  EXPECT_FALSE(judge_run(expecting(Expectation::survived), crashed, rec).passed);
  EXPECT_FALSE(judge_run(expecting(Expectation::aborted), crashed, rec).passed);
  const nlohmann::json aborted = {{"outcome", "aborted"}};
  const nlohmann::json completed = {{"outcome", "completed"}};
  EXPECT_TRUE(judge_run(expecting(Expectation::aborted), aborted, rec).passed);
  EXPECT_TRUE(judge_run(expecting(Expectation::completed), completed, rec).passed);
  EXPECT_FALSE(judge_run(expecting(Expectation::completed), timeout, rec).passed);
  const auto v = judge_run(expecting(Expectation::landed), crashed, rec);
  EXPECT_EQ(v.outcome, "crashed");
  EXPECT_THAT(v.reasons, ::testing::ElementsAre("expected landed, got crashed"));
}

TEST(Verdict, TheCeilingAndTheLimitsAreChecked) {
  const nlohmann::json res = {
      {"outcome", "timeout"}, {"touchdown_offset_m", nullptr}, {"max_tilt_deg", 12.0}};
  EXPECT_FALSE(judge_run(expecting(Expectation::survived), res, {{"max_height_m", 20.5}}).passed);
  EXPECT_TRUE(judge_run(expecting(Expectation::survived), res, {{"max_height_m", 19.9}}).passed);
  RunSpec r = expecting(Expectation::survived);
  r.limits = {{"max_tilt_deg", std::nullopt, 10.0}};
  auto v = judge_run(r, res, {{"max_height_m", 5.0}});
  EXPECT_THAT(v.reasons, ::testing::ElementsAre("max_tilt_deg = 12 outside [-inf, 10]"));
  r.limits = {{"touchdown_offset_m", std::nullopt, 0.35}};
  v = judge_run(r, res, {{"max_height_m", 5.0}});
  EXPECT_THAT(v.reasons, ::testing::ElementsAre("touchdown_offset_m: no value"));
  r.limits = {{"max_tilt_deg", 12.0, 12.0}};  // bounds are inclusive
  EXPECT_TRUE(judge_run(r, res, {{"max_height_m", 5.0}}).passed);
}

TEST(Verdict, ARunWithoutResultFails) {
  const auto v =
      judge_run(expecting(Expectation::survived), std::nullopt, {{"exit", "exited with code 2"}});
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(v.outcome, "no result");
  EXPECT_THAT(v.reasons.at(0), ::testing::HasSubstr("exited with code 2"));
}

}  // namespace
