// The MPC in closed loop with a point-mass plant: attitude follows the
// command through a first-order lag and tilts the thrust (a = g tan(angle)),
// the vertical velocity follows the climb rate through a first-order lag, and
// yaw integrates the yaw rate. The MPC sees position, velocity, acceleration
// and yaw, as from the flight controller's broadcast.
#include "autonomy/planning/mpc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace autonomy::planning {
namespace {

MpcParameters navigation_params() {
  const char* src = std::getenv("HILRIG_SOURCE_DIR");
  const std::filesystem::path root =
      src != nullptr ? std::filesystem::path(src) : std::filesystem::path(HILRIG_TEST_SOURCE_DIR);
  return MpcParameters::load_file(root / "models/autonomy/navigation.yaml");
}

struct Plant {
  double tau_attitude_s = 0.08;
  double tau_climb_s = 0.15;
  double g = 9.81;
  std::array<double, 3> p{}, v{}, a{};
  double roll = 0.0, pitch = 0.0, yaw = 0.0;

  void step(const AttitudeCommand& c, double dt) {
    roll += (c.roll_rad - roll) * dt / tau_attitude_s;
    pitch += (c.pitch_rad - pitch) * dt / tau_attitude_s;
    yaw = wrap_angle(yaw + c.yaw_rate_rad_s * dt);
    const double a_fwd = g * std::tan(pitch), a_left = g * std::tan(roll);
    a[0] = std::cos(yaw) * a_fwd - std::sin(yaw) * a_left;
    a[1] = std::sin(yaw) * a_fwd + std::cos(yaw) * a_left;
    a[2] = (c.climb_rate_m_s - v[2]) / tau_climb_s;
    for (int i = 0; i < 3; ++i) {
      p[i] += v[i] * dt + 0.5 * a[i] * dt * dt;
      v[i] += a[i] * dt;
    }
  }
  MavState measured() const { return {p, v, a, yaw}; }
};

struct FlightStats {
  double max_speed_xy = 0.0;
  double max_tilt = 0.0;
  double max_climb = 0.0;
};

// Flies for `duration_s`; `target_at(t)` gives the target; `each(t, plant)` observes.
template <class TargetAt, class Each>
FlightStats fly(Mpc& mpc, Plant& plant, OperationMode mode, double duration_s, TargetAt&& target_at,
                Each&& each) {
  const double dt = 0.002;
  const int sub = static_cast<int>(std::lround(mpc.params().period_s / dt));
  AttitudeCommand cmd;
  FlightStats run;
  for (int k = 0; k * dt < duration_s; ++k) {
    const double t = k * dt;
    if (k % sub == 0) {
      cmd = mpc.step(plant.measured(), target_at(t), mode);
      EXPECT_TRUE(cmd.status.ok() || cmd.status.result == Result::kSyncInfeasible)
          << cmd.status.message;
      run.max_tilt = std::max({run.max_tilt, std::abs(cmd.roll_rad), std::abs(cmd.pitch_rad)});
      run.max_climb = std::max(run.max_climb, std::abs(cmd.climb_rate_m_s));
    }
    plant.step(cmd, dt);
    run.max_speed_xy = std::max(run.max_speed_xy, std::hypot(plant.v[0], plant.v[1]));
    each(t, plant);
  }
  return run;
}

TEST(Mpc, ParametersAreThePapersTable4) {
  const MpcParameters p = navigation_params();
  EXPECT_DOUBLE_EQ(p.period_s, 0.02);
  EXPECT_DOUBLE_EQ(p.dt_setp_xy_s, 0.15);
  EXPECT_DOUBLE_EQ(p.dt_setp_z_s, 0.5);
  EXPECT_DOUBLE_EQ(p.modes[0].v_max_xy_m_s, 8.33);
  EXPECT_DOUBLE_EQ(p.modes[1].v_max_xy_m_s, 6.0);
  EXPECT_DOUBLE_EQ(p.modes[2].v_max_z_m_s, 0.5);
  EXPECT_DOUBLE_EQ(p.a_max_xy_m_s2, 4.73);
  EXPECT_DOUBLE_EQ(p.j_max_z_m_s3, 50.0);
}

TEST(Mpc, ReachesAStaticTargetInAboutTheOptimalTime) {
  Mpc mpc(navigation_params());
  Plant plant;
  plant.p = {0.0, 0.0, 2.0};
  const NavigationTarget goal{{30.0, 20.0, 6.0}, {0.0, 0.0, 0.0}, 1.0};
  // The open-loop optimum, for comparison.
  const double planned = mpc.step(plant.measured(), goal, OperationMode::kNormal).time_to_target_s;
  ASSERT_GT(planned, 5.0);
  double arrived = -1.0;
  double overshoot = 0.0;
  const double dir[2] = {30.0 / std::hypot(30.0, 20.0), 20.0 / std::hypot(30.0, 20.0)};
  const FlightStats run = fly(
      mpc, plant, OperationMode::kNormal, 25.0, [&](double) { return goal; },
      [&](double t, const Plant& pl) {
        const double err = std::hypot(pl.p[0] - 30.0, pl.p[1] - 20.0, pl.p[2] - 6.0);
        if (err < 0.3 && arrived < 0.0) arrived = t;
        if (err >= 0.5) arrived = -1.0;  // left again
        const double along = (pl.p[0] - 30.0) * dir[0] + (pl.p[1] - 20.0) * dir[1];
        overshoot = std::max(overshoot, along);
      });
  EXPECT_GT(arrived, 0.0);
  EXPECT_LT(arrived, planned + 3.0) << "planned " << planned;
  EXPECT_LT(std::hypot(plant.p[0] - 30.0, plant.p[1] - 20.0, plant.p[2] - 6.0), 0.1);
  EXPECT_LT(std::hypot(plant.v[0], plant.v[1], plant.v[2]), 0.05);
  EXPECT_LT(overshoot, 0.5);
  EXPECT_NEAR(plant.yaw, 1.0, 0.01);
  // Limits: speed along the dominant axis, attitude from a_max, climb rate.
  EXPECT_LT(run.max_speed_xy, 8.33 * 1.05);
  EXPECT_LT(run.max_tilt, std::atan2(4.73, 9.81) * 1.1);
  EXPECT_LE(run.max_climb, 1.0 + 1e-9);
}

TEST(Mpc, TracksATargetMovingAt15KmH) {
  Mpc mpc(navigation_params());
  Plant plant;
  plant.p = {0.0, 0.0, 8.0};
  const double speed = 4.17;
  auto target_at = [&](double t) {
    return NavigationTarget{{20.0 + speed * t, -10.0, 3.0}, {speed, 0.0, 0.0}, 0.0};
  };
  double worst_pos = 0.0, worst_vel = 0.0;
  double matched = -1.0;  // first time within 0.3 m/s of the target velocity
  fly(mpc, plant, OperationMode::kNormal, 30.0, target_at, [&](double t, const Plant& pl) {
    const NavigationTarget tg = target_at(t);
    const double ev = std::hypot(pl.v[0] - speed, pl.v[1], pl.v[2]);
    if (matched < 0.0 && ev < 0.3 && std::hypot(pl.p[0] - tg.p_world_m[0], pl.p[1] + 10.0) < 1.0) {
      matched = t;
    }
    if (t > 20.0) {
      worst_pos =
          std::max(worst_pos, std::hypot(pl.p[0] - tg.p_world_m[0], pl.p[1] + 10.0, pl.p[2] - 3.0));
      worst_vel = std::max(worst_vel, ev);
    }
  });
  EXPECT_GT(matched, 0.0);
  EXPECT_LT(matched, 15.0);
  EXPECT_LT(worst_pos, 0.3);
  EXPECT_LT(worst_vel, 0.1);
}

TEST(Mpc, ExplorationModeCapsTheSpeed) {
  Mpc mpc(navigation_params());
  Plant plant;
  const NavigationTarget goal{{80.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, 0.0};
  const FlightStats run = fly(
      mpc, plant, OperationMode::kExploration, 20.0, [&](double) { return goal; },
      [](double, const Plant&) {});
  EXPECT_GT(run.max_speed_xy, 5.8);
  EXPECT_LT(run.max_speed_xy, 6.0 * 1.03);
  EXPECT_NEAR(plant.p[0], 80.0, 0.1);
}

TEST(Mpc, PickingModeDescendsSlowly) {
  Mpc mpc(navigation_params());
  Plant plant;
  plant.p = {0.0, 0.0, 6.0};
  const NavigationTarget goal{{0.0, 0.0, 1.0}, {0.0, 0.0, 0.0}, 0.0};
  const FlightStats run = fly(
      mpc, plant, OperationMode::kPicking, 15.0, [&](double) { return goal; },
      [](double, const Plant&) {});
  EXPECT_LE(run.max_climb, 0.5 + 1e-9);
  EXPECT_GT(run.max_climb, 0.45);
  EXPECT_NEAR(plant.p[2], 1.0, 0.05);
}

}  // namespace
}  // namespace autonomy::planning
