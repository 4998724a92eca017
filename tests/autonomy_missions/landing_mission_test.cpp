// The landing state machine with the real MPC in a closed loop around a
// point-mass MAV with first-order attitude response, a pattern driving at
// 15 km/h on a 20 m circle, and an ideal detector that sees the pattern within a range.
#include "autonomy/missions/landing_mission.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <vector>

#include "point_mass_mav.hpp"

namespace autonomy::missions {
namespace {

std::filesystem::path models() {
  const char* s = std::getenv("HILRIG_SOURCE_DIR");
  return std::filesystem::path(s ? s : ".") / "models";
}

struct Outcome {
  bool landed = false;
  std::string outcome;
  double t_first_detection = -1, t_touchdown = -1, offset_m = 99;
  std::string final_state;
  int pressing_steps = 0;                           // touchdown steps that commanded a descent
  std::vector<double> decision_heading_errors_rad;  // heading off the target's travel, per decision
  std::vector<std::string> events;                  // every mission event, in order
  int motors_off_off_platform = 0;                  // rotors-off requests anywhere but on it
  int control_requests = 0;                         // obtain_control requests
  double t_motors_on = -1, t_motors_off = -1;       // first motors-on, last motors-off request
  double max_tilt_rad = 0;
  double lowest_off_platform_m = 99;     // lowest true height off the platform after a touchdown
  double lowest_beside_m = 99;           // lowest true height more than 1 m beside the pattern
  std::vector<double> decision_times_s;  // times of the landing decisions
};

bool has_event(const Outcome& r, const std::string& e) {
  return std::find(r.events.begin(), r.events.end(), e) != r.events.end();
}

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
  // Switch 5 reads closed from this true height up on, to the end (0: never).
  double switch_5_stuck_closed_from_m = 0.0;
  // A foot clips the platform's edge: switch 1 closes whenever the MAV is at the
  // platform's height next to it (within 1.3 m of its centre) but not on it.
  bool edge_contact = false;
  // At the start of the final descent a gust throws the MAV 3 m aside onto the ground.
  bool knocked_to_ground_in_final_descent = false;
  // At the start of the final descent a gust pushes the MAV 1.5 m aside, in the air.
  bool pushed_aside_in_final_descent = false;
  // The N1 takes control authority away at this time (compass failsafe) and refuses
  // it back until `authority_back_s` (negative: never).
  double authority_lost_s = -1.0;
  double authority_back_s = -1.0;
  // The first touchdown slides off the platform's edge 0.2 s after the feet touch
  // (the N1 still has the rotors on: it refuses to disarm on the moving platform).
  bool slide_off_first_touchdown = false;
  // The first touchdown is on the platform's edge: the MAV tips over it (tilt grows
  // at 1 rad/s) while the N1 still has the rotors on.
  bool tips_over_the_edge = false;
  // One motor gives no thrust: armed and commanded to climb, the MAV tips over.
  bool dead_motor = false;
  // No GNSS fix (GPS health 0) from the first detection on for this long.
  double gnss_outage_after_detection_s = 0.0;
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
  bool stuck_5 = false;
  bool knocked = false;
  bool pushed = false;
  int touchdown_steps = 0;
  bool slid = false;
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
    in.tilt_rad = mav.tilt;
    const bool refused = options.authority_lost_s >= 0 && t >= options.authority_lost_s &&
                         t < options.authority_back_s;
    if (refused) mav.authority = false;
    in.has_authority = mav.authority;
    if (result.t_first_detection >= 0 &&
        t < result.t_first_detection + options.gnss_outage_after_detection_s)
      in.gps_health = 0;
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
    const double off_centre =
        std::max(std::abs(target[0] - mav.p[0]), std::abs(target[1] - mav.p[1]));
    if (options.edge_contact && !on_platform && off_centre < 1.3 && mav.p[2] <= pattern_h + 0.05)
      (*in.foot_switches)[1] = true;
    if (options.switch_5_stuck_closed_from_m > 0 &&
        mav.p[2] >= options.switch_5_stuck_closed_from_m)
      stuck_5 = true;
    if (stuck_5) (*in.foot_switches)[5] = true;

    const auto out = mission.step(in);
    result.events.insert(result.events.end(), out.events.begin(), out.events.end());
    if (out.request == FcRequest::motors_off && !on_platform) ++result.motors_off_off_platform;
    if (out.request == FcRequest::obtain_control) ++result.control_requests;
    if (out.request == FcRequest::motors_on && result.t_motors_on < 0) result.t_motors_on = t;
    if (out.request == FcRequest::motors_off) result.t_motors_off = t;
    result.max_tilt_rad = std::max(result.max_tilt_rad, mav.tilt);
    if (mission.first_detection_s() && result.t_first_detection < 0)
      result.t_first_detection = *mission.first_detection_s();
    if (out.state == "touchdown") ++touchdown_steps;
    if (options.tips_over_the_edge && !slid) {
      mav.tilt = out.state == "touchdown" ? mav.tilt + 1.0 * dt : 0.0;
      result.max_tilt_rad = std::max(result.max_tilt_rad, mav.tilt);
      if (out.state == "fly_to_search" && touchdown_steps > 0) slid = true;  // it climbed away
    }
    if (options.slide_off_first_touchdown && !slid && touchdown_steps == 10) {
      slid = true;
      mav.p[0] = target[0] + 1.5;  // off the side, at the platform's height
      mav.p[1] = target[1];
    }
    if (options.knocked_to_ground_in_final_descent && !knocked && out.state == "final_descent") {
      knocked = true;
      mav.p = {target[0] + 3.0, target[1], 0.0};
      mav.v = {0, 0, 0};
      continue;
    }
    if (options.pushed_aside_in_final_descent && !pushed && out.state == "final_descent") {
      pushed = true;
      mav.p[0] = target[0] + 1.5;
      mav.p[1] = target[1];
    }
    if (dist > 1.0 && mav.status == FcStatus::in_air && !result.decision_times_s.empty())
      result.lowest_beside_m = std::min(result.lowest_beside_m, mav.p[2]);
    for (const auto& e : out.events) {
      if (e != "landing_decision") continue;
      result.decision_times_s.push_back(t);
      const double travel = std::atan2(target_v[1], target_v[0]);
      result.decision_heading_errors_rad.push_back(
          std::abs(std::remainder(travel - mav.yaw, 2 * std::numbers::pi)));
    }
    switch (out.request) {
      case FcRequest::obtain_control:
        mav.authority = !refused;
        break;
      case FcRequest::motors_on:
        if (mav.status == FcStatus::standby) mav.armed = true;
        break;
      case FcRequest::motors_off:
        if (mav.status == FcStatus::standby) mav.armed = false;
        if (!options.refuse_motors_off) mav.status = FcStatus::standby;
        break;
      default:
        break;
    }
    if (out.state == "touchdown" && out.climb_rate_m_s && *out.climb_rate_m_s < 0 &&
        !out.navigation) {
      if (++result.pressing_steps >= options.refused_steps) mav.status = FcStatus::standby;
    }
    if (!on_platform && touchdown_steps > 0)
      result.lowest_off_platform_m = std::min(result.lowest_off_platform_m, mav.p[2]);
    if (out.finished) {
      result.landed = out.outcome == "landed";
      result.outcome = out.outcome;
      result.t_touchdown = t;
      result.offset_m = std::hypot(target[0] - mav.p[0], target[1] - mav.p[1]);
      break;
    }
    // Armed on the ground, the N1 flies the climb command and reports "in air" above 0.3 m.
    if (mav.status == FcStatus::standby && mav.armed && out.climb_rate_m_s &&
        *out.climb_rate_m_s > 0) {
      if (options.dead_motor) {
        mav.tilt += 2.0 * dt;  // it tips over the dead rotor's arm instead of lifting
      } else {
        mav.p[2] += *out.climb_rate_m_s * dt;
      }
      if (mav.p[2] > 0.3) mav.status = FcStatus::in_air;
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
// Campaign c1_landing_200, seed 7: the vehicle turned away in the final descent
// and the MAV went on down 3 m beside it. Off the platform, it goes back to the
// approach (up to the glide path) and decides again.
TEST(LandingMission, AFinalDescentPushedOffThePlatformGoesBackToTheApproach) {
  const auto r = fly(15.0, 4.1667, 180.0, {.pushed_aside_in_final_descent = true});
  EXPECT_TRUE(has_event(r, "descent_off_platform"));
  EXPECT_GE(r.decision_times_s.size(), 2u) << "a second landing decision";
  EXPECT_TRUE(r.landed) << r.outcome << " in " << r.final_state;
  EXPECT_LT(r.offset_m, 0.75) << "on the platform";
  EXPECT_GT(r.lowest_beside_m, 1.7 + 0.3) << "never down at the platform's height beside it";
}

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

// Foot switches alone do not decide a touchdown. A switch stuck closed from 3 m
// (the c1_landing_faults case) is found suspect in the air, and one foot clipping
// the platform's edge then is one switch, not two: no rotors off beside the vehicle.
TEST(LandingMission, AStuckSwitchAndAnEdgeContactDoNotStopTheRotorsOffThePlatform) {
  const auto r =
      fly(15.0, 4.1667, 120.0, {.switch_5_stuck_closed_from_m = 3.0, .edge_contact = true});
  EXPECT_TRUE(has_event(r, "suspect_switch_5"));
  EXPECT_FALSE(has_event(r, "suspect_switch_1")) << "the edge is touched low, not in the air";
  EXPECT_EQ(r.motors_off_off_platform, 0);
  ASSERT_TRUE(r.landed) << "ended in " << r.final_state << " outcome " << r.outcome;
  EXPECT_LT(r.offset_m, 0.75);
}

// Feet on the ground beside the vehicle, every switch closed: the own height is
// far below the pattern's, so it is no touchdown. The MAV climbs away, searches
// again and lands on the platform.
TEST(LandingMission, ContactOnTheGroundBesideThePlatformIsRejectedAndTheMavTriesAgain) {
  const auto r = fly(15.0, 4.1667, 180.0, {.knocked_to_ground_in_final_descent = true});
  EXPECT_TRUE(has_event(r, "touchdown_rejected"));
  EXPECT_EQ(r.motors_off_off_platform, 0);
  ASSERT_TRUE(r.landed) << "ended in " << r.final_state << " outcome " << r.outcome;
  EXPECT_LT(r.offset_m, 0.75);
}

// Sliding off the moving platform's edge before the rotors are off: the feet open,
// the mission stops pressing down and climbs away instead of following the MAV to
// the ground, then lands again.
TEST(LandingMission, FeetLeavingThePlatformBeforeTheRotorsAreOffMeanClimbingAway) {
  const auto r =
      fly(15.0, 4.1667, 180.0,
          {.refuse_motors_off = true, .refused_steps = 100, .slide_off_first_touchdown = true});
  EXPECT_TRUE(has_event(r, "touchdown_lost"));
  ASSERT_TRUE(r.landed) << "ended in " << r.final_state << " outcome " << r.outcome;
  EXPECT_LT(r.offset_m, 0.75);
  EXPECT_GT(r.lowest_off_platform_m - 1.7, -1.0) << "fell most of the way to the ground";
}

// Feet on the edge of the moving platform, tipping over it before the N1 has the
// rotors off: the mission climbs away at 20 deg of tilt instead of pressing on.
TEST(LandingMission, TippingOverThePlatformsEdgeMeansClimbingAway) {
  const auto r = fly(15.0, 4.1667, 180.0,
                     {.refuse_motors_off = true, .refused_steps = 200, .tips_over_the_edge = true});
  EXPECT_TRUE(has_event(r, "touchdown_tipping"));
  EXPECT_LT(r.max_tilt_rad, 0.35 + 0.05);
  ASSERT_TRUE(r.landed) << "ended in " << r.final_state << " outcome " << r.outcome;
}

// The compass failsafe takes authority away in flight: the mission stops flying its
// plan, asks again once a second while the N1 refuses, and lands once it has it back.
TEST(LandingMission, LostAuthorityIsAskedBackOnceASecondAndTheLandingResumes) {
  const auto r = fly(15.0, 4.1667, 180.0, {.authority_lost_s = 12.0, .authority_back_s = 20.5});
  EXPECT_TRUE(has_event(r, "authority_lost"));
  EXPECT_TRUE(has_event(r, "authority_regained"));
  // One request to start with, then one a second over the 8.5 s refused (9 at t = 12..20).
  EXPECT_GE(r.control_requests, 1 + 8);
  EXPECT_LE(r.control_requests, 1 + 10);
  ASSERT_TRUE(r.landed) << "ended in " << r.final_state << " outcome " << r.outcome;
  EXPECT_LT(r.offset_m, 0.75);
}

// Without a GNSS fix the N1 dead-reckons: no landing decision until the fix returns.
TEST(LandingMission, NoLandingDecisionWithoutAGnssFix) {
  const double outage_s = 10.0;
  const auto r = fly(15.0, 4.1667, 180.0, {.gnss_outage_after_detection_s = outage_s});
  ASSERT_TRUE(r.landed) << "ended in " << r.final_state << " outcome " << r.outcome;
  ASSERT_FALSE(r.decision_times_s.empty());
  for (double t : r.decision_times_s) EXPECT_GE(t, r.t_first_detection + outage_s);
  const auto nominal = fly(15.0, 4.1667, 180.0);
  ASSERT_FALSE(nominal.decision_times_s.empty());
  EXPECT_LT(nominal.decision_times_s.front(), r.t_first_detection + outage_s)
      << "the outage must cover a decision the nominal flight takes";
}

TEST(LandingMission, KeepsSearchingWhenNothingIsSeen) {
  const auto r = fly(0.0, 4.1667, 40.0);
  EXPECT_FALSE(r.landed);
  EXPECT_EQ(r.final_state, "search");
  EXPECT_LT(r.t_first_detection, 0);
}

TEST(LandingMission, StartsByAskingForControlThenArmingAndClimbing) {
  const auto params = LandingMissionParams::load_file(models() / "autonomy/landing_mission.yaml");
  LandingMission mission(params);
  MissionInputs in;
  in.fc_status = FcStatus::standby;
  EXPECT_EQ(mission.step(in).request, FcRequest::obtain_control);
  in.has_authority = true;
  in.t_s = 0.02;
  EXPECT_EQ(mission.step(in).state, "take_off");
  in.t_s = 0.04;
  const auto first = mission.step(in);
  EXPECT_EQ(first.request, FcRequest::motors_on);
  ASSERT_TRUE(first.climb_rate_m_s);
  EXPECT_DOUBLE_EQ(*first.climb_rate_m_s, params.takeoff_climb_rate_m_s);
  EXPECT_FALSE(first.navigation) << "a vertical climb: no MPC target on the ground";
  in.t_s = 0.06;
  EXPECT_EQ(mission.step(in).request, FcRequest::none) << "motors-on is asked once a second";
  in.t_s = 0.04 + params.takeoff_retry_s;
  EXPECT_EQ(mission.step(in).request, FcRequest::motors_on) << "still on the ground: again";
}

TEST(LandingMission, TakeOffEndsInTheAirAtTheTakeOffHeight) {
  const auto params = LandingMissionParams::load_file(models() / "autonomy/landing_mission.yaml");
  LandingMission mission(params);
  MissionInputs in;
  in.has_authority = true;
  in.fc_status = FcStatus::standby;
  EXPECT_EQ(mission.step(in).state, "take_off");
  in.fc_status = FcStatus::in_air;  // the N1 says "in air" from 0.3 m
  in.mav.p_world_m = {0.0, 0.0, params.takeoff_height_m - 0.05};
  for (int i = 0; i < 10; ++i) {
    in.t_s += 0.02;
    EXPECT_EQ(mission.step(in).state, "take_off") << "still climbing at " << in.t_s << " s";
  }
  in.mav.p_world_m[2] = params.takeoff_height_m + 0.01;
  in.t_s += 0.02;
  EXPECT_EQ(mission.step(in).state, "fly_to_search");
}

// The paper's broken ESC at take-off: the MAV tips instead of lifting. The mission
// stops the motors within 1 s of arming, while the N1 still accepts it (on the
// ground, standby), long before a flip (70 deg), and ends aborted.
TEST(LandingMission, ADeadMotorAtTakeOffStopsTheMotorsOnTheGroundWithinOneSecond) {
  const auto r = fly(15.0, 4.1667, 20.0, {.dead_motor = true});
  EXPECT_TRUE(has_event(r, "takeoff_failure"));
  EXPECT_EQ(r.outcome, "aborted");
  ASSERT_GE(r.t_motors_on, 0);
  ASSERT_GE(r.t_motors_off, r.t_motors_on);
  EXPECT_LT(r.t_motors_off - r.t_motors_on, 1.0);
  EXPECT_LT(r.max_tilt_rad, 0.5);
}

}  // namespace
}  // namespace autonomy::missions
