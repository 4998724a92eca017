// Requests and answers of plan-trajectory, checked by integrating the
// returned phases independently.
#include "autonomy/plan_tool/plan_request.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace autonomy::plan_tool {
namespace {

using nlohmann::json;

const char* kLimits = R"("limits":{"v_max":[8.33,8.33,1],"a_max":[4.73,4.73,10],"j_max":[5,5,50]})";

json ask(const std::string& line, AnswerOptions o = {}) {
  return json::parse(answer_line(line, o));
}

// Integrates the answer's phases from `p0`, `v0`, `a0` (one axis).
std::array<double, 3> integrate(const json& axis, double p, double v, double a) {
  for (const auto& ph : axis.at("phases")) {
    const double t = ph.at("t"), j = ph.at("j");
    p += v * t + a * t * t / 2 + j * t * t * t / 6;
    v += a * t + j * t * t / 2;
    a += j * t;
  }
  return {p, v, a};
}

TEST(PlanRequest, SynchronizedAnswerReachesTheTargetTogether) {
  const json out = ask(std::string(R"({"mode":"synchronized","start":{"p":[1,2,3],"v":[1,0,0]},)") +
                       R"("target":{"p":[30,-10,5],"v":[0,1,0]},)" + kLimits + "}");
  ASSERT_EQ(out.at("status"), "ok") << out.dump();
  const double T = out.at("duration");
  const double start[3][3] = {{1, 1, 0}, {2, 0, 0}, {3, 0, 0}};
  const double target[3][2] = {{30, 0}, {-10, 1}, {5, 0}};
  for (int i = 0; i < 3; ++i) {
    const json& axis = out.at("axes")[i];
    EXPECT_NEAR(axis.at("duration").get<double>(), T, 1e-9);
    const auto end = integrate(axis, start[i][0], start[i][1], start[i][2]);
    EXPECT_NEAR(end[0], target[i][0], 1e-8);
    EXPECT_NEAR(end[1], target[i][1], 1e-8);
    EXPECT_NEAR(end[2], 0.0, 1e-8);
  }
}

TEST(PlanRequest, TimeOptimalAxesHaveTheirOwnDurations) {
  const json out = ask(std::string(R"({"mode":"time_optimal","start":{"p":[0,0,0]},)") +
                       R"("target":{"p":[40,1,0.5]},)" + kLimits + "}");
  ASSERT_EQ(out.at("status"), "ok");
  const double dx = out.at("axes")[0].at("duration"), dy = out.at("axes")[1].at("duration");
  EXPECT_GT(dx, dy + 1.0);
  EXPECT_DOUBLE_EQ(out.at("duration").get<double>(), dx);
}

TEST(PlanRequest, InterceptMeetsTheTarget) {
  const json out = ask(
      std::string(
          R"({"mode":"intercept","id":"c1","start":{"p":[0,0,8]},"target":{"p":[30,10,1.7]},)") +
      R"("target_velocity":[4.17,0,0],)" + kLimits + "}");
  ASSERT_EQ(out.at("status"), "ok") << out.dump();
  EXPECT_EQ(out.at("id"), "c1");
  const double T = out.at("duration");
  const auto x = integrate(out.at("axes")[0], 0, 0, 0);
  EXPECT_NEAR(x[0], 30 + 4.17 * T, 1e-7);
  EXPECT_NEAR(x[1], 4.17, 1e-8);
  EXPECT_NEAR(out.at("intercept").at("p")[0].get<double>(), 30 + 4.17 * T, 1e-9);
}

TEST(PlanRequest, OptionalLowerLimitsDefaultToNegatedMaxima) {
  // With v_min = -0.5 the move back takes longer than with the default -8.33.
  const std::string base =
      R"({"mode":"time_optimal","start":{"p":[0,0,0]},"target":{"p":[-20,0,0]},)";
  const json fast = ask(base + kLimits + "}");
  const json slow = ask(
      base +
      R"("limits":{"v_max":[8.33,8.33,1],"v_min":[-0.5,-8.33,-1],"a_max":[4.73,4.73,10],"j_max":[5,5,50]}})");
  ASSERT_EQ(fast.at("status"), "ok");
  ASSERT_EQ(slow.at("status"), "ok");
  EXPECT_GT(slow.at("axes")[0].at("duration").get<double>(), 35.0);
  EXPECT_LT(fast.at("axes")[0].at("duration").get<double>(), 8.0);
}

TEST(PlanRequest, MalformedLinesNameWhatIsWrong) {
  struct Case {
    std::string line, expect;
  };
  const std::string lim = kLimits;
  const Case cases[] = {
      {"{bad", "invalid JSON"},
      {"[1,2]", "expected a JSON object"},
      {R"({"start":{"p":[0,0,0]}})", "mode: missing"},
      {R"({"mode":"fastest","start":{"p":[0,0,0]},"target":{"p":[1,1,1]},)" + lim + "}",
       "\"fastest\" is not one of"},
      {R"({"mode":"time_optimal","target":{"p":[1,1,1]},)" + lim + "}", "start: missing"},
      {R"({"mode":"time_optimal","start":{"p":[0,0]},"target":{"p":[1,1,1]},)" + lim + "}",
       "start.p: expected an array of 3"},
      {R"({"mode":"time_optimal","start":{"p":[0,0,0]},"target":{"p":[1,1,1]},"limits":{"v_max":[1,1,1],"a_max":[1,1,1]}})",
       "limits.j_max: missing"},
      {R"({"mode":"time_optimal","start":{"p":[0,0,0]},"target":{"p":[1,"x",1]},)" + lim + "}",
       "target.p[1]: expected a number"},
      {R"({"mode":"time_optimal","start":{"p":[0,0,0]},"target":{"p":[1,1,1]},"target_velocity":[1,0,0],)" +
           lim + "}",
       "only for mode \"intercept\""},
      {R"({"mode":"intercept","start":{"p":[0,0,0]},"target":{"p":[1,1,1]},)" + lim + "}",
       "target_velocity: missing"},
      {R"({"mode":"time_optimal","start":{"p":[0,0,0]},"target":{"p":[1,1,1]},"limits":{"v_max":[1,1,1],"a_max":[1,1,1],"j_max":[1,0,1]}})",
       "axis y: j_max = 0 must be > 0"},
  };
  for (const Case& c : cases) {
    const json out = ask(c.line);
    EXPECT_EQ(out.at("status"), "error") << c.line;
    EXPECT_NE(out.at("message").get<std::string>().find(c.expect), std::string::npos)
        << c.line << " -> " << out.at("message");
  }
}

TEST(PlanRequest, InfeasibleTargetsSayWhy) {
  const json out = ask(
      std::string(
          R"({"mode":"synchronized","start":{"p":[0,0,0]},"target":{"p":[1,1,1],"v":[0,0,2]},)") +
      kLimits + "}");
  EXPECT_EQ(out.at("status"), "infeasible");
  EXPECT_NE(out.at("message").get<std::string>().find("axis z: target v = 2"), std::string::npos);
}

TEST(PlanRequest, SamplesFollowTheTrajectory) {
  AnswerOptions o;
  o.sample_period_s = 0.1;
  const json out =
      ask(std::string(R"({"mode":"synchronized","start":{"p":[0,0,0]},"target":{"p":[5,5,1]},)") +
              kLimits + "}",
          o);
  ASSERT_EQ(out.at("status"), "ok");
  const json& s = out.at("samples");
  ASSERT_GT(s.size(), 10u);
  EXPECT_NEAR(s[0].at("p")[0].get<double>(), 0.0, 1e-12);
  EXPECT_NEAR(s[1].at("t").get<double>(), 0.1, 1e-12);
}

}  // namespace
}  // namespace autonomy::plan_tool
