// The flight controller's fused estimate: follows the GNSS error with its lag,
// height from the barometer since take-off, small correlated velocity and
// attitude errors, GPS health and outages.
#include "rig/sensors/fused_navigation.hpp"

#include <gtest/gtest.h>

#include "stats.hpp"

namespace rig::sensors {
namespace {

using test::variance;

FusedNavigationParams params() {
  return FusedNavigationParams::load(test::load_model("sensors/fused_navigation.yaml"));
}

GnssMeasurement gnss_at(const Eigen::Vector3d& p, int sats = 12) {
  GnssMeasurement m;
  m.has_fix = true;
  m.p_ned_m = p;
  m.satellites_used = sats;
  return m;
}

TEST(FusedNavigationModel, PositionFollowsAGnssJumpWithItsTimeConstant) {
  const FusedNavigationParams p = params();
  FusedNavigationModel nav(p, 1);
  NavigationTruth truth;
  truth.p_ned_m = {10.0, 20.0, -5.0};
  BarometerSample baro;
  // GNSS epochs at 5 Hz, 100 Hz steps; a 3 m jump of the GNSS error at t = 0.
  const Eigen::Vector3d offset(3.0, 0.0, 0.0);
  auto epoch = [&](int k) {
    return k % 20 == 0
               ? std::optional(gnss_at(truth.p_ned_m + (k == 0 ? Eigen::Vector3d::Zero() : offset)))
               : std::nullopt;
  };
  FusedNavigation out;
  out = nav.step(0.01, truth, epoch(0), baro);
  EXPECT_NEAR((out.p_ned_m - truth.p_ned_m).norm(), 0.0, 1e-12);  // first fix taken as is
  const int steps = static_cast<int>(p.position_time_constant_s / 0.01);
  for (int k = 1; k <= steps; ++k) out = nav.step(0.01, truth, epoch(k), baro);
  // After one time constant, sampled on 0.2 s epochs: 1 - exp(-1) of the jump.
  EXPECT_NEAR(out.p_ned_m.x() - truth.p_ned_m.x(), 3.0 * (1.0 - std::exp(-1.0)), 1e-9);
  for (int k = steps + 1; k <= 10 * steps; ++k) out = nav.step(0.01, truth, epoch(k), baro);
  EXPECT_NEAR(out.p_ned_m.x() - truth.p_ned_m.x(), 3.0, 1e-3);
  EXPECT_TRUE(out.gnss_valid);
  EXPECT_EQ(out.gps_health, 5);
}

TEST(FusedNavigationModel, HeightAboveTakeOffCarriesTheBarometerDrift) {
  FusedNavigationParams p = params();
  BarometerParams bp;
  bp.noise_pa = 0.0;
  bp.drift_random_walk_m_sqrt_s = 0.0;
  BarometerModel baro(bp, 1);
  baro.set_drift_rate_m_s(0.01);  // 1 m per 100 s
  FusedNavigationModel nav(p, 2);
  NavigationTruth truth;
  FusedNavigation out;
  out = nav.step(0.01, truth, std::nullopt, baro.step(0.01, 5.0, 0.0, false));
  nav.latch_takeoff_reference();
  for (int k = 0; k < 10000; ++k) {  // 100 s, climbing to 10 m in the first 10 s
    const double h = std::min(10.0, k * 0.01);
    truth.p_ned_m.z() = -h;
    out = nav.step(0.01, truth, std::nullopt, baro.step(0.01, 5.0 + h, h, true));
  }
  // Truth 10 m, plus 1 m of drift since take-off, less the lag of a ramp (0.01 m/s x 0.3 s).
  EXPECT_NEAR(out.height_above_takeoff_m, 11.0 - 0.003, 0.002);
  EXPECT_FALSE(out.gnss_valid);
  EXPECT_EQ(out.gps_health, 0);
}

TEST(FusedNavigationModel, VelocityAndAttitudeErrorsHaveTheirSigma) {
  const FusedNavigationParams p = params();
  FusedNavigationModel nav(p, 3);
  NavigationTruth truth;
  truth.v_ned_m_s = {5.0, 0.0, 0.0};
  std::vector<double> ve, roll;
  for (int k = 0; k < 200000; ++k) {  // 2000 s: 1000 velocity and 200 attitude correlation times
    const auto out = nav.step(0.01, truth, std::nullopt, BarometerSample{});
    ve.push_back(out.v_ned_m_s.x() - 5.0);
    const Eigen::Quaterniond e = out.q_ned_body * truth.q_ned_body.conjugate();
    roll.push_back(2.0 * e.x());  // small angle about x
  }
  EXPECT_NEAR(std::sqrt(variance(ve)), p.velocity_sigma_m_s, 0.1 * p.velocity_sigma_m_s);
  EXPECT_NEAR(std::sqrt(variance(roll)), p.attitude_sigma_rad, 0.2 * p.attitude_sigma_rad);
}

TEST(FusedNavigationModel, GpsHealthBySatellitesAndOutage) {
  const FusedNavigationParams p = params();
  FusedNavigationModel nav(p, 4);
  EXPECT_EQ(nav.gps_health(p.satellites_for_health_1 - 1), 0);
  EXPECT_EQ(nav.gps_health(p.satellites_for_health_1), 1);
  EXPECT_EQ(nav.gps_health(p.satellites_for_health_5), 5);
  EXPECT_EQ(nav.gps_health(40), 5);
  NavigationTruth truth;
  auto out = nav.step(0.2, truth, gnss_at({1.0, 0.0, 0.0}, p.satellites_for_health_5), {});
  EXPECT_EQ(out.gps_health, 5);
  GnssMeasurement lost;  // outage: epochs without a fix
  // Stale after 1 s: from then on the N1 dead-reckons, its position error
  // integrating its velocity error (truth is at rest, so the estimate is the error).
  Eigen::Vector2d expected(1.0, 0.0);
  for (int k = 0; k < 10; ++k) {
    out = nav.step(0.2, truth, lost, {});
    if (!out.gnss_valid) expected += 0.2 * out.v_ned_m_s.head<2>();
  }
  EXPECT_FALSE(out.gnss_valid);
  EXPECT_EQ(out.gps_health, 0);
  EXPECT_NEAR(out.p_ned_m.x(), expected.x(), 1e-12);
  EXPECT_NEAR(out.p_ned_m.y(), expected.y(), 1e-12);
  EXPECT_GT((out.p_ned_m.head<2>() - Eigen::Vector2d(1.0, 0.0)).norm(), 1e-4) << "it drifts";
}

}  // namespace
}  // namespace rig::sensors
