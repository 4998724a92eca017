// The landing state machine with the real MPC in a closed loop around a
// point-mass MAV with first-order attitude response, a pattern driving at
// 15 km/h on a 20 m circle, and an ideal detector that sees the pattern within a range.
#include "autonomy/missions/landing_mission.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <vector>

namespace autonomy::missions {
namespace {

std::filesystem::path models() {
  const char* s = std::getenv("HILRIG_SOURCE_DIR");
  return std::filesystem::path(s ? s : ".") / "models";
}

struct PointMassMav {
  std::array<double, 3> p{}, v{}, a{};
  double roll = 0, pitch = 0, yaw = 0, climb = 0;
  FcStatus status = FcStatus::standby;
  bool authority = false;

  void step(const planning::AttitudeCommand& c, double dt, double g) {
    // The identified first-order attitude response of a DJI-interfaced MAV
    // (shared/spec/devices.md: tau 0.25-0.27 s).
    constexpr double tau_attitude = 0.25, tau_climb = 0.3;
    roll += (c.roll_rad - roll) * dt / tau_attitude;
    pitch += (c.pitch_rad - pitch) * dt / tau_attitude;
    climb += (c.climb_rate_m_s - climb) * dt / tau_climb;
    yaw += c.yaw_rate_rad_s * dt;
    // Heading frame: pitch > 0 accelerates forward, roll > 0 to the left.
    const double ax_h = g * std::tan(pitch), ay_h = g * std::tan(roll);
    const double ax = std::cos(yaw) * ax_h - std::sin(yaw) * ay_h;
    const double ay = std::sin(yaw) * ax_h + std::cos(yaw) * ay_h;
    a = {ax, ay, (climb - v[2]) / dt};
    v[0] += ax * dt;
    v[1] += ay * dt;
    v[2] = climb;
    for (int i = 0; i < 3; ++i) p[i] += v[i] * dt;
  }
};

struct Outcome {
  bool landed = false;
  std::string outcome;
  double t_first_detection = -1, t_touchdown = -1, offset_m = 99;
  std::string final_state;
  int pressing_steps = 0;                           // touchdown steps that commanded a descent
  std::vector<double> decision_heading_errors_rad;  // heading off the target's travel, per decision
};

struct FlyOptions {
  // The N1 refuses the disarm request in the air (as the M100 does) and stops the
  // rotors itself only after `refused_steps` steps.
  bool refuse_motors_off = false;
  int refused_steps = 50;
  // The camera cannot see the pattern when the feet are closer to it than this [m].
  double blind_above_pattern_m = 0.0;
  // The height the mission gets is this much below the truth (barometer error) [m].
  double height_reads_low_m = 0.0;
  // The MAV cannot turn (a yaw-rate command does nothing).
  bool yaw_frozen = false;
};

Outcome fly(double detection_range_m, double target_speed_m_s, double time_limit_s,
            const FlyOptions& options = {}) {
  const auto params = LandingMissionParams::load_file(models() / "autonomy/landing_mission.yaml");
  const auto mpc_params = planning::MpcParameters::load_file(models() / "autonomy/navigation.yaml");
  LandingMission mission(params);
  planning::Mpc mpc(mpc_params);
  PointMassMav mav;
  mav.p = {-25, -15, 0};
  constexpr double dt = 0.02, pattern_h = 1.7, g = 9.81;
  Outcome result;
  std::optional<double> last_seen_s;
  for (double t = 0; t < time_limit_s; t += dt) {
    // A circle of the figure eight: radius 20 m through the field centre.
    const double angle = target_speed_m_s * t / 20.0;
    const std::array<double, 2> target{20 + 20 * std::cos(angle), 20 * std::sin(angle)};
    const std::array<double, 2> target_v{-target_speed_m_s * std::sin(angle),
                                         target_speed_m_s * std::cos(angle)};
    MissionInputs in;
    in.t_s = t;
    in.mav.p_world_m = mav.p;
    in.mav.p_world_m[2] -= options.height_reads_low_m;
    in.mav.v_world_m_s = mav.v;
    in.mav.a_world_m_s2 = mav.a;  // the flight controller broadcasts it
    in.mav.yaw_rad = mav.yaw;
    in.fc_status = mav.status;
    in.has_authority = mav.authority;
    const double dist = std::hypot(target[0] - mav.p[0], target[1] - mav.p[1]);
    const bool too_close = mav.p[2] - pattern_h < options.blind_above_pattern_m;
    if (dist < detection_range_m && !too_close) last_seen_s = t;
    if (last_seen_s) {  // an ideal filter: predicts exactly, remembers when it last saw
      in.target = TargetEstimate{target, target_v, pattern_h, 0, *last_seen_s == t, *last_seen_s};
    }
    const bool on_platform = std::abs(target[0] - mav.p[0]) < 0.75 &&
                             std::abs(target[1] - mav.p[1]) < 0.75 && mav.p[2] <= pattern_h + 0.01;
    in.foot_switches = std::array<bool, 8>{};
    if (on_platform || mav.p[2] <= 0.0) in.foot_switches->fill(true);

    const auto out = mission.step(in);
    for (const auto& e : out.events) {
      if (e != "landing_decision") continue;
      const double travel = std::atan2(target_v[1], target_v[0]);
      result.decision_heading_errors_rad.push_back(
          std::abs(std::remainder(travel - mav.yaw, 2 * std::numbers::pi)));
    }
    switch (out.request) {
      case FcRequest::obtain_control:
        mav.authority = true;
        break;
      case FcRequest::take_off:
        mav.status = FcStatus::taking_off;
        break;
      case FcRequest::motors_off:
        if (!options.refuse_motors_off) mav.status = FcStatus::standby;
        break;
      default:
        break;
    }
    if (out.state == "touchdown" && out.climb_rate_m_s && *out.climb_rate_m_s < 0 &&
        !out.navigation) {
      if (++result.pressing_steps >= options.refused_steps) mav.status = FcStatus::standby;
    }
    if (out.finished) {
      result.landed = out.outcome == "landed";
      result.outcome = out.outcome;
      result.t_touchdown = t;
      result.offset_m = std::hypot(target[0] - mav.p[0], target[1] - mav.p[1]);
      break;
    }
    if (mav.status == FcStatus::taking_off) {
      mav.p[2] += 1.5 * dt;
      if (mav.p[2] >= 1.2) mav.status = FcStatus::in_air;
    } else if (mav.status == FcStatus::in_air) {
      planning::AttitudeCommand c;
      if (out.navigation) c = mpc.step(in.mav, *out.navigation, out.mode);
      if (!out.navigation && out.climb_rate_m_s) c.climb_rate_m_s = *out.climb_rate_m_s;
      if (out.yaw_rate_rad_s) c.yaw_rate_rad_s = *out.yaw_rate_rad_s;
      if (options.yaw_frozen) c.yaw_rate_rad_s = 0;
      mav.step(c, dt, g);
      if (on_platform) {  // riding on the platform
        mav.p[2] = std::max(mav.p[2], pattern_h);
        mav.v = {target_v[0], target_v[1], 0};
      }
      mav.p[2] = std::max(mav.p[2], 0.0);
    }
    result.final_state = out.state;
  }
  if (mission.first_detection_s()) result.t_first_detection = *mission.first_detection_s();
  return result;
}

TEST(LandingMission, LandsOnAPatternMovingAt15KmH) {
  const auto r = fly(15.0, 4.1667, 120.0);
  ASSERT_TRUE(r.landed) << "ended in " << r.final_state << " outcome " << r.outcome;
  EXPECT_LT(r.offset_m, 0.75) << "touched down off the platform";
  EXPECT_GT(r.t_first_detection, 0);
  // The paper's best from first detection to touchdown was 7.8 s.
  EXPECT_LT(r.t_touchdown - r.t_first_detection, 12.0);
}

// The M100 refuses to disarm in the air, and on a moving platform it is in the
// air: the mission presses down (the paper's large negative setpoint) until
// the flight controller has the rotors off, and only then has landed.
TEST(LandingMission, AfterTouchdownItPressesDownUntilTheRotorsAreOff) {
  const auto r = fly(15.0, 4.1667, 120.0, {.refuse_motors_off = true, .refused_steps = 50});
  ASSERT_TRUE(r.landed) << "ended in " << r.final_state << " outcome " << r.outcome;
  EXPECT_EQ(r.pressing_steps, 50);
  EXPECT_LT(r.offset_m, 0.75);
}

// The last decimetres are flown blind: the bottom camera is too close to see the
// pattern, and a barometer that reads low near the platform (ground effect) makes
// the MAV believe it is nearly down. The final descent goes on until the feet touch.
TEST(LandingMission, FinalDescentGoesOnWhenTheCameraIsTooCloseToSeeThePattern) {
  const auto r =
      fly(15.0, 4.1667, 120.0, {.blind_above_pattern_m = 0.5, .height_reads_low_m = 0.45});
  ASSERT_TRUE(r.landed) << "ended in " << r.final_state << " outcome " << r.outcome;
  EXPECT_LT(r.offset_m, 0.75) << "touched down off the platform";
}

// The landing decision needs the relative orientation: heading along the vehicle's
// travel. A MAV that cannot turn decides only while the circling vehicle happens
// to drive its way.
TEST(LandingMission, DecidesToLandOnlyWhenHeadingAlongTheVehiclesTravel) {
  const auto params = LandingMissionParams::load_file(models() / "autonomy/landing_mission.yaml");
  for (const bool frozen : {false, true}) {
    const auto r = fly(15.0, 4.1667, 120.0, {.yaw_frozen = frozen});
    if (!frozen) {
      EXPECT_TRUE(r.landed) << "ended in " << r.final_state;
    }
    for (double e : r.decision_heading_errors_rad) {
      EXPECT_LT(e, params.decision_yaw_error_rad) << (frozen ? "frozen yaw" : "free yaw");
    }
  }
}

TEST(LandingMission, KeepsSearchingWhenNothingIsSeen) {
  const auto r = fly(0.0, 4.1667, 40.0);
  EXPECT_FALSE(r.landed);
  EXPECT_EQ(r.final_state, "search");
  EXPECT_LT(r.t_first_detection, 0);
}

TEST(LandingMission, StartsByAskingForControlThenTakingOff) {
  const auto params = LandingMissionParams::load_file(models() / "autonomy/landing_mission.yaml");
  LandingMission mission(params);
  MissionInputs in;
  in.fc_status = FcStatus::standby;
  EXPECT_EQ(mission.step(in).request, FcRequest::obtain_control);
  in.has_authority = true;
  in.t_s = 0.02;
  EXPECT_EQ(mission.step(in).state, "take_off");
  in.t_s = 0.04;
  EXPECT_EQ(mission.step(in).request, FcRequest::take_off);
  in.t_s = 0.06;
  EXPECT_EQ(mission.step(in).request, FcRequest::none) << "the take-off task is requested once";
}

TEST(LandingMission, TakeOffEndsWhenTheFlightControllerReportsInAir) {
  // With ground effect the fused (barometric) height can stay below 1 m for a long time
  // after the N1 has finished its take-off task; the N1's status decides.
  const auto params = LandingMissionParams::load_file(models() / "autonomy/landing_mission.yaml");
  LandingMission mission(params);
  MissionInputs in;
  in.has_authority = true;
  in.fc_status = FcStatus::standby;
  EXPECT_EQ(mission.step(in).state, "take_off");
  in.t_s = 0.02;
  EXPECT_EQ(mission.step(in).request, FcRequest::take_off);
  in.fc_status = FcStatus::taking_off;
  in.mav.p_world_m = {0.0, 0.0, 0.92};
  for (int i = 0; i < 100; ++i) {
    in.t_s += 0.02;
    EXPECT_EQ(mission.step(in).state, "take_off") << "still taking off at " << in.t_s << " s";
  }
  in.fc_status = FcStatus::in_air;
  in.t_s += 0.02;
  EXPECT_EQ(mission.step(in).state, "fly_to_search");
}

}  // namespace
}  // namespace autonomy::missions
