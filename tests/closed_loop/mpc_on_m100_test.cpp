// The autonomy's MPC (and the treasure hunt's descent servo) flying the rig's ODE
// Matrice 100 under its emulated N1 (tilt, climb rate and yaw rate, as the autonomy
// commands it over the wire), holding a point 1 m over the ground in the treasure
// hunt's wind: how still it holds on the truth, with the N1's estimate errors, and
// with the servo estimating them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <random>

#include "../rig_vehicle/flight_fixture.hpp"
#include "autonomy/missions/relative_servo.hpp"
#include "autonomy/missions/treasure_hunt_mission.hpp"
#include "autonomy/planning/mpc.hpp"

namespace {

using autonomy::planning::Mpc;
using autonomy::planning::MpcParameters;
using autonomy::planning::NavigationTarget;
using autonomy::planning::OperationMode;
using rig::vehicle::FlightControllerSetpoint;
using rig::vehicle::HorizontalMode;
using rig::vehicle::VerticalMode;
using rig::vehicle::YawMode;
using rig::vehicle::test::Flight;
using rig::vehicle::test::models_dir;

struct Hold {
  double rms_m = 0, max_m = 0;
};

struct Errors {
  double velocity_m_s = 0;  //!< sigma of the N1's velocity error per axis (Gauss-Markov, 2 s)
  double tilt_rad = 0;      //!< sigma of its attitude error per axis (Gauss-Markov, 10 s)
};

// Holds the point under the MAV at 1 m for `seconds` (the first 10 s not judged). With
// `servo`, the goal comes from the mission's RelativeServo fed with images of the point
// at 10 Hz, 0.1 s old, their centres 2 cm off (sigma); without, from the true offset.
Hold hold_low(const Errors& errors, const autonomy::missions::RelativeServoParams* servo_params,
              double seconds = 60) {
  rig::world::WorldParams wp = rig::world::WorldParams::load_default(models_dir());
  wp.wind.steady_world_m_s = {1.5, 0.8, 0.0};  // the treasure hunt's wind
  wp.wind.gust_std_horizontal_m_s = 0.5;
  wp.wind.gust_correlation_time_s = 3.0;
  wp.wind.max_speed_m_s = 10.0;
  Flight f(3, wp);
  f.hover_at(1.0);
  Mpc mpc(MpcParameters::load_file(models_dir() + "/autonomy/navigation.yaml"));
  std::optional<autonomy::missions::RelativeServo> servo;
  if (servo_params) servo.emplace(*servo_params);
  const double z_hold = f.state().p_world_m.z();
  const Eigen::Vector2d point = f.state().p_world_m.head<2>();
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  const auto gauss_markov = [&](Eigen::Vector2d& e, double sigma, double tau_s, double dt) {
    e += -e * (dt / tau_s) +
         sigma * std::sqrt(2 * dt / tau_s) * Eigen::Vector2d(normal(rng), normal(rng));
  };
  Eigen::Vector2d v_error = Eigen::Vector2d::Zero(), tilt_error = Eigen::Vector2d::Zero();
  Eigen::Vector3d v_prev = f.state().v_world_m_s, a = Eigen::Vector3d::Zero();
  std::deque<std::pair<double, Eigen::Vector2d>> exposures;  // (t, true offset point - MAV)
  if (servo) servo->reset(f.world->time_s());
  double sum2 = 0, max_m = 0;
  int n = 0, tick = 0;
  const double t_judged = f.world->time_s() + 10, t_end = f.world->time_s() + seconds;
  while (f.world->time_s() < t_end) {
    const double t = f.world->time_s();
    const auto s = f.state();
    gauss_markov(v_error, errors.velocity_m_s, 2.0, 0.02);
    gauss_markov(tilt_error, errors.tilt_rad, 10.0, 0.02);
    autonomy::planning::MavState m;
    m.p_world_m = {s.p_world_m.x(), s.p_world_m.y(), s.p_world_m.z()};
    m.v_world_m_s = {s.v_world_m_s.x() + v_error.x(), s.v_world_m_s.y() + v_error.y(),
                     s.v_world_m_s.z()};
    m.a_world_m_s2 = {a.x(), a.y(), a.z()};
    m.yaw_rad = rig::vehicle::test::euler_rpy(s.q_world_body).z();
    const Eigen::Vector2d offset = point - s.p_world_m.head<2>();
    NavigationTarget goal;
    goal.p_world_m = {point.x(), point.y(), z_hold};
    if (servo) {
      servo->predict(t, {m.v_world_m_s[0], m.v_world_m_s[1]}, {0, 0});
      exposures.emplace_back(t, offset);
      if (++tick % 5 == 0 && exposures.front().first <= t - 0.1 + 1e-9) {
        // The detector's centre errs by about 2 cm low down.
        const Eigen::Vector2d seen =
            exposures.front().second + 0.02 * Eigen::Vector2d(normal(rng), normal(rng));
        servo->correct(exposures.front().first, {seen.x(), seen.y()});
      }
      while (exposures.size() > 1 && exposures[1].first <= t - 0.1 + 1e-9) exposures.pop_front();
      if (servo->fresh(t)) {
        goal.p_world_m = {m.p_world_m[0] + servo->offset_m()[0],
                          m.p_world_m[1] + servo->offset_m()[1], z_hold};
        goal.v_world_m_s = {servo->velocity_error_m_s()[0], servo->velocity_error_m_s()[1], 0};
      }
    }
    const auto c = mpc.step(m, goal, OperationMode::kPicking);
    FlightControllerSetpoint sp;
    sp.horizontal = HorizontalMode::kTiltAngle;
    sp.vertical = VerticalMode::kClimbRate;
    sp.yaw_mode = YawMode::kRate;
    // The autonomy's roll accelerates left, the vehicle's right; the N1 holds its own
    // (erring) attitude.
    sp.x = -c.roll_rad + tilt_error.x();
    sp.y = c.pitch_rad + tilt_error.y();
    sp.z = c.climb_rate_m_s;
    sp.yaw = c.yaw_rate_rad_s;
    f.fly(sp, 0.02);
    const auto after = f.state();
    a += 0.5 * ((after.v_world_m_s - v_prev) / 0.02 - a);
    v_prev = after.v_world_m_s;
    if (f.world->time_s() < t_judged) continue;
    const double e = (after.p_world_m.head<2>() - point).norm();
    sum2 += e * e;
    max_m = std::max(max_m, e);
    ++n;
  }
  return {std::sqrt(sum2 / n), max_m};
}

// On the truth, in the treasure hunt's wind (1.7 m/s, gusts 0.5 m/s over 3 s), the MPC
// and the N1 hold the point to a few centimetres: the lookahead's steady lag only.
TEST(MpcOnM100, OnTheTruthHoldsAPointLowDownInGustyWind) {
  const Hold h = hold_low({}, nullptr);
  RecordProperty("max_m", std::to_string(h.max_m));
  EXPECT_LT(h.max_m, 0.05);
}

// With the N1's velocity error (0.1 m/s for 2 s) and attitude error (0.5 deg) the same
// loop wanders about twice as far (rms 0.071 m, 0.138 m at most): the MPC flies the
// estimated velocity to the target's. The mission's servo, fed 10 images/s of the
// point, estimates the error and takes a third of that out (rms 0.047 m, at most
// 0.118 m; with the gain at 1/s: 0.058 m, at 3/s: 0.048 m).
TEST(MpcOnM100, TheServoTakesOutTheFlightControllersVelocityError) {
  const Errors n1{0.1, 0.0087};
  const Hold plain = hold_low(n1, nullptr);
  const auto p = autonomy::missions::TreasureHuntParams::load_file(
                     models_dir() + "/autonomy/treasure_hunt_mission.yaml")
                     .servo;
  const Hold served = hold_low(n1, &p);
  RecordProperty("plain_rms_m", std::to_string(plain.rms_m));
  RecordProperty("plain_max_m", std::to_string(plain.max_m));
  RecordProperty("servo_rms_m", std::to_string(served.rms_m));
  RecordProperty("servo_max_m", std::to_string(served.max_m));
  EXPECT_GT(plain.max_m, 0.1);
  EXPECT_LT(served.rms_m, 0.75 * plain.rms_m)
      << served.max_m << " m at most against " << plain.max_m;
}

}  // namespace
