// The emulated N1 in closed loop with the ODE airframe: the tilt step response
// against the identified first-order behaviour (90 % within 0.5-0.8 s, no
// overshoot past the command, the tilt limit held), climb and yaw-rate limits,
// the automatic tasks and the hover failsafe.
#include "rig/vehicle/flight_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flight_fixture.hpp"

namespace rig::vehicle {
namespace {

using test::euler_rpy;
using test::Flight;

constexpr double kDeg = std::numbers::pi / 180.0;

FlightControllerSetpoint tilt(double roll, double pitch) {
  FlightControllerSetpoint sp;
  sp.horizontal = HorizontalMode::kTiltAngle;
  sp.vertical = VerticalMode::kClimbRate;
  sp.yaw_mode = YawMode::kRate;
  sp.x = roll;
  sp.y = pitch;
  return sp;
}

struct StepResult {
  double t63_s = -1.0;
  double t90_s = -1.0;
  double max_rad = 0.0;
};

StepResult tilt_step(double command_rad, int axis) {
  Flight f;
  f.hover_at(10.0);
  const double t0 = f.world->time_s();
  StepResult r;
  f.fly(axis == 0 ? tilt(command_rad, 0.0) : tilt(0.0, command_rad), 2.0, true, [&] {
    const double a = euler_rpy(f.state().q_world_body)[axis];
    r.max_rad = std::max(r.max_rad, a);
    const double target = std::min(command_rad, f.params.flight_controller.tilt_max_rad);
    if (r.t63_s < 0.0 && a >= (1.0 - std::exp(-1.0)) * target) r.t63_s = f.world->time_s() - t0;
    if (r.t90_s < 0.0 &&
        a >= 0.9 * std::min(command_rad, f.params.flight_controller.tilt_max_rad)) {
      r.t90_s = f.world->time_s() - t0;
    }
  });
  return r;
}

TEST(FlightController, TwentyDegreePitchStepReachesNinetyPercentInHalfToEightTenthsOfASecond) {
  const StepResult r = tilt_step(20.0 * kDeg, 1);
  EXPECT_GE(r.t90_s, 0.5);
  EXPECT_LE(r.t90_s, 0.8);
  EXPECT_LE(r.max_rad, 20.0 * kDeg + 0.5 * kDeg) << "overshoot beyond the 0.5 deg accuracy";
  // A first-order response reaches 63 % at its time constant (identified 0.25-0.27 s).
  EXPECT_GE(r.t63_s, 0.22);
  EXPECT_LE(r.t63_s, 0.32);
}

TEST(FlightController, TwentyDegreeRollStepBehavesLikePitch) {
  const StepResult r = tilt_step(20.0 * kDeg, 0);
  EXPECT_GE(r.t90_s, 0.5);
  EXPECT_LE(r.t90_s, 0.8);
  EXPECT_LE(r.max_rad, 20.0 * kDeg + 0.5 * kDeg);
}

TEST(FlightController, TiltCommandBeyondTheLimitStopsAtTheLimit) {
  Flight f;
  const StepResult r = tilt_step(60.0 * kDeg, 1);
  EXPECT_LE(r.max_rad, f.params.flight_controller.tilt_max_rad + 0.5 * kDeg);
  EXPECT_GE(r.max_rad, f.params.flight_controller.tilt_max_rad - 1.0 * kDeg);
}

TEST(FlightController, ClimbAndDescentRatesStayWithinTheLimits) {
  Flight f;
  f.hover_at(5.0);
  FlightControllerSetpoint sp = tilt(0, 0);
  sp.z = 20.0;
  double vz_max = 0.0;
  f.fly(sp, 4.0, true, [&] { vz_max = std::max(vz_max, f.state().v_world_m_s.z()); });
  const auto& fc = f.params.flight_controller;
  EXPECT_LE(vz_max, fc.climb_rate_max_m_s * 1.02);
  EXPECT_GE(vz_max, fc.climb_rate_max_m_s * 0.97);
  sp.z = -20.0;
  double vz_min = 0.0;
  f.fly(sp, 4.0, true, [&] { vz_min = std::min(vz_min, f.state().v_world_m_s.z()); });
  EXPECT_GE(vz_min, -fc.descent_rate_max_m_s * 1.02);
  EXPECT_LE(vz_min, -fc.descent_rate_max_m_s * 0.97);
}

TEST(FlightController, YawRateStaysWithinTheLimit) {
  Flight f;
  f.hover_at(5.0);
  FlightControllerSetpoint sp = tilt(0, 0);
  sp.yaw = 10.0;
  double r_max = 0.0;
  f.fly(sp, 4.0, true, [&] {
    const Eigen::Vector3d w = f.state().q_world_body * f.state().w_body_rad_s;
    r_max = std::max(r_max, w.z());
  });
  const double limit = f.params.flight_controller.yaw_rate_max_rad_s;
  EXPECT_LE(r_max, limit * 1.02);
  EXPECT_GE(r_max, limit * 0.95);
}

TEST(FlightController, YawAngleModeTurnsToTheHeading) {
  Flight f;
  f.hover_at(5.0);
  FlightControllerSetpoint sp = tilt(0, 0);
  sp.yaw_mode = YawMode::kAngle;
  sp.yaw = 2.0;
  f.fly(sp, 5.0);
  EXPECT_NEAR(euler_rpy(f.state().q_world_body).z(), 2.0, 0.02);
}

TEST(FlightController, VelocityModeInBodyFrameFliesForward) {
  Flight f;
  f.hover_at(5.0);
  FlightControllerSetpoint yaw_to = tilt(0, 0);
  yaw_to.yaw_mode = YawMode::kAngle;
  yaw_to.yaw = 0.5 * std::numbers::pi;
  f.fly(yaw_to, 4.0);
  FlightControllerSetpoint sp;
  sp.horizontal = HorizontalMode::kVelocity;
  sp.frame = HorizontalFrame::kBody;
  sp.vertical = VerticalMode::kClimbRate;
  sp.yaw_mode = YawMode::kAngle;
  sp.yaw = 0.5 * std::numbers::pi;
  sp.x = 3.0;  // forward = world +y after the turn
  f.fly(sp, 6.0);
  EXPECT_NEAR(f.state().v_world_m_s.y(), 3.0, 0.2);  // N1 velocity accuracy ~0.2 m/s
  EXPECT_NEAR(f.state().v_world_m_s.x(), 0.0, 0.2);
}

TEST(FlightController, PositionOffsetModeArrivesAtTheOffset) {
  Flight f;
  f.hover_at(5.0);
  const Eigen::Vector3d p0 = f.state().p_world_m;
  FlightControllerSetpoint sp;
  sp.horizontal = HorizontalMode::kPositionOffset;
  sp.vertical = VerticalMode::kHeight;
  sp.z = 5.0;
  sp.yaw_mode = YawMode::kRate;
  // The autonomy sends the remaining offset each period, as with a fixed target.
  const Eigen::Vector2d target = p0.head<2>() + Eigen::Vector2d(6.0, -4.0);
  const double end = f.world->time_s() + 12.0;
  while (f.world->time_s() < end) {
    const Eigen::Vector2d off = target - f.state().p_world_m.head<2>();
    sp.x = off.x();
    sp.y = off.y();
    f.fly(sp, 0.02);
  }
  EXPECT_LT((f.state().p_world_m.head<2>() - target).norm(), 0.1);
}

TEST(FlightController, TakeOffClimbsToAboutOnePointTwoMetresAndReportsInAir) {
  Flight f;
  auto& fc = f.mav->flight_controller();
  EXPECT_EQ(fc.status(), FlightStatus::kStandby);
  EXPECT_EQ(fc.land(), CommandResult::kRejected);
  EXPECT_EQ(fc.take_off(), CommandResult::kAccepted);
  bool saw_taking_off = false;
  while (fc.status() != FlightStatus::kInAir && f.world->time_s() < 10.0) {
    f.world->step();
    saw_taking_off = saw_taking_off || fc.status() == FlightStatus::kTakingOff;
  }
  EXPECT_TRUE(saw_taking_off);
  ASSERT_EQ(fc.status(), FlightStatus::kInAir);
  f.fly({}, 3.0, false);  // no setpoints: hover where take-off ended
  const double h = f.state().p_world_m.z() - fc.home_world_m().z();
  EXPECT_NEAR(h, f.params.flight_controller.takeoff_height_m, 0.1);
  EXPECT_FALSE(fc.failsafe_active()) << "no setpoint was ever sent";
}

TEST(FlightController, LandingTouchesDownAndStopsTheMotors) {
  Flight f;
  f.hover_at(3.0);
  auto& fc = f.mav->flight_controller();
  ASSERT_EQ(fc.land(), CommandResult::kAccepted);
  bool saw_landing = false;
  bool saw_finishing = false;
  f.fly({}, 12.0, false, [&] {
    saw_landing = saw_landing || fc.status() == FlightStatus::kLanding;
    saw_finishing = saw_finishing || fc.status() == FlightStatus::kFinishingLanding;
  });
  EXPECT_TRUE(saw_landing);
  EXPECT_TRUE(saw_finishing);
  EXPECT_EQ(fc.status(), FlightStatus::kStandby);
  EXPECT_FALSE(fc.motors_are_on());
  EXPECT_NEAR(f.state().p_world_m.z(), test::standing_height_m(f.params), 0.01);
}

// Under SDK control: the autonomy presses the MAV down after touchdown (the
// paper's large negative setpoint); the N1 sees a descent commanded and none
// happening, and stops the rotors as after its landing task. A descent in the
// air is not a landing, however long.
TEST(FlightController, PressingDownOnTheGroundStopsTheMotorsButDescendingDoesNot) {
  Flight f;
  f.hover_at(6.0);
  auto& fc = f.mav->flight_controller();
  const auto& p = f.params.flight_controller;
  FlightControllerSetpoint down;
  down.horizontal = HorizontalMode::kVelocity;
  down.vertical = VerticalMode::kClimbRate;
  down.z = -(p.ground_detect_descent_m_s + 0.5);
  // Descending from 6 m at that rate takes longer than ground_detect_time_s.
  bool stopped_in_the_air = false;
  double touchdown_s = -1;
  f.fly(down, 12.0, true, [&] {
    const bool on_ground = f.state().p_world_m.z() < test::standing_height_m(f.params) + 0.02;
    if (on_ground && touchdown_s < 0) touchdown_s = f.world->time_s();
    if (!on_ground && fc.status() != FlightStatus::kInAir) stopped_in_the_air = true;
  });
  EXPECT_FALSE(stopped_in_the_air);
  ASSERT_GT(touchdown_s, 0) << "never reached the ground";
  EXPECT_EQ(fc.status(), FlightStatus::kStandby);
  EXPECT_FALSE(fc.motors_are_on());
  EXPECT_NEAR(f.state().p_world_m.z(), test::standing_height_m(f.params), 0.01);
}

TEST(FlightController, GoHomeClimbsReturnsAndLands) {
  Flight f;
  f.hover_at(3.0);
  auto& fc = f.mav->flight_controller();
  FlightControllerSetpoint sp;
  sp.horizontal = HorizontalMode::kVelocity;
  sp.vertical = VerticalMode::kClimbRate;
  sp.x = 4.0;
  sp.y = 3.0;
  f.fly(sp, 5.0);
  ASSERT_GT(f.state().p_world_m.head<2>().norm(), 15.0);
  ASSERT_EQ(fc.go_home(), CommandResult::kAccepted);
  double h_max = 0.0;
  f.fly({}, 40.0, false,
        [&] { h_max = std::max(h_max, f.state().p_world_m.z() - fc.home_world_m().z()); });
  EXPECT_NEAR(h_max, f.params.flight_controller.go_home_height_m, 0.5);
  EXPECT_EQ(fc.status(), FlightStatus::kStandby);
  EXPECT_LT((f.state().p_world_m.head<2>() - fc.home_world_m().head<2>()).norm(),
            f.params.flight_controller.go_home_arrival_radius_m + 0.2);
}

TEST(FlightController, WhenSetpointsStopItHoversInPlace) {
  Flight f;
  f.hover_at(4.0);
  auto& fc = f.mav->flight_controller();
  FlightControllerSetpoint sp;
  sp.horizontal = HorizontalMode::kVelocity;
  sp.vertical = VerticalMode::kClimbRate;
  sp.x = 5.0;
  f.fly(sp, 4.0);
  EXPECT_FALSE(fc.failsafe_active());
  const double h = f.state().p_world_m.z();
  f.fly(sp, 10.0, false);  // the autonomy went silent
  EXPECT_TRUE(fc.failsafe_active());
  EXPECT_EQ(fc.counters().failsafe_entries, 1);
  EXPECT_LT(f.state().v_world_m_s.norm(), 0.05);
  EXPECT_NEAR(f.state().p_world_m.z(), h, 0.2);
  f.fly(sp, 0.1);  // setpoints again: it follows them
  EXPECT_FALSE(fc.failsafe_active());
}

TEST(FlightController, SetpointsAreIgnoredWithMotorsOffAndDuringTasks) {
  Flight f;
  auto& fc = f.mav->flight_controller();
  fc.set_setpoint(tilt(0, 0), 0.0);
  EXPECT_EQ(fc.counters().setpoints_ignored, 1);
  fc.take_off();
  f.world->step();
  fc.set_setpoint(tilt(0, 0), f.world->time_s());
  EXPECT_EQ(fc.counters().setpoints_ignored, 2);
}

}  // namespace
}  // namespace rig::vehicle
