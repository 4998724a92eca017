// The judges on synthetic samples: the geometry of the platform, the switch
// counts and the order of the checks, with the thresholds of models/judges.
#include "rig/app/judge.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

using rig::app::LandingJudge;
using rig::app::LandingJudgeParams;
using rig::app::MavSample;
using rig::app::ProcessStates;
using rig::app::RunSample;
using rig::app::SurvivalJudge;

const std::filesystem::path kModels = HILRIG_TEST_SOURCE_DIR "/models";
constexpr double kPlatformRadius_m = 0.75 * std::numbers::sqrt2;  // a 1.5 m square platform

RunSample at(double t_s, const MavSample& m, Eigen::Vector3d top = {10, 5, 1.2}) {
  return {.t_s = t_s, .mavs = {m}, .platform_top_world_m = top};
}

MavSample flying(Eigen::Vector3d p) {
  return {.id = "mav1", .p_world_m = p, .motors_on = true, .in_air = true};
}

ProcessStates running() {
  return {.autonomy = {std::nullopt}, .mission_state = {"descend"}};
}

LandingJudge landing_judge(double time_limit_s = 60) {
  return LandingJudge(LandingJudgeParams::load_file(kModels / "judges/landing.yaml"),
                      kPlatformRadius_m, time_limit_s);
}

TEST(LandingJudge, ThresholdsComeFromTheModelFile) {
  const auto p = LandingJudgeParams::load_file(kModels / "judges/landing.yaml");
  EXPECT_EQ(p.crash_tilt_deg, 70.0);
  EXPECT_EQ(p.touchdown_min_closed_switches, 2);
  EXPECT_EQ(p.landed_min_closed_switches, 4);
  EXPECT_EQ(p.platform_height_tolerance_m, 0.1);
}

TEST(LandingJudge, RotorsOffOnThePlatformIsALandingWithTouchdownAndOffset) {
  auto judge = landing_judge();
  judge.observe(at(1.0, flying({10, 5, 5})));
  EXPECT_FALSE(judge.verdict(at(1.0, flying({10, 5, 5})), running()));
  auto touching = flying({10.3, 5.4, 1.3});  // 0.5 m from the centre, feet on the platform
  touching.closed_foot_switches = 2;
  judge.observe(at(7.0, touching));
  EXPECT_FALSE(judge.verdict(at(7.0, touching), running()));
  auto landed = touching;
  landed.closed_foot_switches = 4;
  landed.motors_on = false;
  landed.in_air = false;
  const auto v = judge.verdict(at(8.5, landed), running());
  ASSERT_TRUE(v);
  EXPECT_EQ(v->outcome, "landed");
  EXPECT_TRUE(v->success);
  EXPECT_EQ(v->t_touchdown_s, 7.0);
  EXPECT_EQ(v->t_landed_s, 8.5);
  EXPECT_NEAR(*v->touchdown_offset_m, 0.5, 1e-12);
}

TEST(LandingJudge, RotorsOffBesideThePlatformIsAnAbortOnTheGround) {
  auto judge = landing_judge();
  judge.observe(at(1.0, flying({0, 0, 5})));
  MavSample ground = flying({10, 5 + kPlatformRadius_m + 0.01, 1.3});  // just outside the corner
  ground.closed_foot_switches = 8;
  ground.motors_on = false;
  const auto v = judge.verdict(at(9.0, ground), running());
  ASSERT_TRUE(v);
  EXPECT_EQ(v->outcome, "aborted");
  EXPECT_FALSE(v->success);
  EXPECT_FALSE(v->t_touchdown_s);
  EXPECT_NEAR(*v->touchdown_offset_m, kPlatformRadius_m + 0.01, 1e-12);
}

TEST(LandingJudge, BelowThePlatformTopByMoreThanTheToleranceIsNotOnIt) {
  auto judge = landing_judge();
  judge.observe(at(1.0, flying({0, 0, 5})));
  MavSample low = flying({10, 5, 1.2 - 0.11});
  low.closed_foot_switches = 4;
  low.motors_on = false;
  EXPECT_EQ(judge.verdict(at(2.0, low), running())->outcome, "aborted");
}

TEST(LandingJudge, StandingBeforeTakeOffIsNeitherALandingNorACrash) {
  auto judge = landing_judge();
  MavSample standing{.id = "mav1", .p_world_m = {10, 5, 1.3}, .closed_foot_switches = 8};
  // Tilted 80 degrees on the ground: not airborne yet, so no crash.
  standing.q_world_body = Eigen::AngleAxisd(80 * std::numbers::pi / 180, Eigen::Vector3d::UnitX());
  judge.observe(at(0.5, standing));
  EXPECT_FALSE(judge.verdict(at(0.5, standing), running()));
  EXPECT_EQ(judge.max_tilt_deg(), 0.0);
}

// A dead rotor at take-off: the MAV tips over on the ground with its rotors turning.
TEST(LandingJudge, TippingOverOnTheGroundWithTheRotorsOnIsACrash) {
  auto judge = landing_judge();
  MavSample tipping{.id = "mav1", .p_world_m = {10, 5, 0.3}, .closed_foot_switches = 4};
  tipping.motors_on = true;
  tipping.q_world_body = Eigen::AngleAxisd(75 * std::numbers::pi / 180, Eigen::Vector3d::UnitX());
  judge.observe(at(0.5, tipping));
  EXPECT_NEAR(judge.max_tilt_deg(), 75.0, 1e-9);
  const auto v = judge.verdict(at(0.5, tipping), running());
  ASSERT_TRUE(v);
  EXPECT_EQ(v->outcome, "crashed");
}

TEST(LandingJudge, TiltBeyondTheLimitOnceAirborneIsACrash) {
  auto judge = landing_judge();
  auto m = flying({0, 0, 5});
  judge.observe(at(1.0, m));
  m.q_world_body = Eigen::AngleAxisd(71 * std::numbers::pi / 180, Eigen::Vector3d::UnitY());
  judge.observe(at(1.001, m));
  EXPECT_NEAR(judge.max_tilt_deg(), 71.0, 1e-9);
  const auto v = judge.verdict(at(1.02, m), running());
  ASSERT_TRUE(v);
  EXPECT_EQ(v->outcome, "crashed");
  EXPECT_EQ(v->detail, "mav1 tilted beyond 70 deg");
}

TEST(LandingJudge, ProcessExitsDecideBeforeTheTimeLimit) {
  auto judge = landing_judge(10);
  const auto m = flying({0, 0, 5});
  judge.observe(at(1, m));
  ProcessStates killed = running();
  killed.autonomy[0] = rig::supervisor::ExitStatus{.exited = false, .signal = 9};
  EXPECT_EQ(judge.verdict(at(20, m), killed)->outcome, "crashed");
  ProcessStates ended = running();
  ended.autonomy[0] = rig::supervisor::ExitStatus{.exited = true, .code = 0};
  EXPECT_EQ(judge.verdict(at(20, m), ended)->outcome, "aborted");
  ProcessStates basestation = running();
  basestation.basestation = rig::supervisor::ExitStatus{.exited = true, .code = 3};
  EXPECT_EQ(judge.verdict(at(2, m), basestation)->detail, "basestation exited with code 3");
  const auto timeout = judge.verdict(at(10, m), running());
  ASSERT_TRUE(timeout);
  EXPECT_EQ(timeout->outcome, "timeout");
  EXPECT_EQ(timeout->detail, "time limit of 10 s reached; mav1 in descend");
}

TEST(SurvivalJudge, CompletesAtTheTimeLimitWhenNothingCrashed) {
  SurvivalJudge judge(70, 6);
  const auto m = flying({0, 0, 2});
  judge.observe(at(1, m));
  EXPECT_FALSE(judge.verdict(at(5.98, m), running()));
  const auto v = judge.verdict(at(6, m), running());
  ASSERT_TRUE(v);
  EXPECT_EQ(v->outcome, "completed");
  EXPECT_TRUE(v->success);
}

TEST(MakeJudge, NamesTheKindsItKnows) {
  EXPECT_NO_THROW(rig::app::make_judge("landing", kModels, 1, 60));
  EXPECT_NO_THROW(rig::app::make_judge("survival", kModels, 1, 60));
  EXPECT_THROW(rig::app::make_judge("picking", kModels, 1, 60), std::invalid_argument);
}

}  // namespace
