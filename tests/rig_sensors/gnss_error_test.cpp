// GNSS error models against their closed-form statistics and the paper's drift.
#include "rig/sensors/gnss_error.hpp"

#include <gtest/gtest.h>

#include "stats.hpp"

namespace rig::sensors {
namespace {

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

using test::mean;
using test::variance;

GnssAtmosphereParams atmosphere() {
  return GnssAtmosphereParams::load(test::load_model("sensors/gnss.yaml").child("atmosphere"));
}

TEST(GnssAtmosphericError, DriftOver1280sMatchesTheoryAndReachesThePapers7_9m) {
  // Horizontal drift |e(t) - e(0)| of a stationary GM pair is Rayleigh with
  // s_r^2 = 2 sigma^2 (1 - exp(-t/tau)), so P(drift > d) = exp(-d^2 / (2 s_r^2)).
  const GnssAtmosphereParams p = atmosphere();
  const double t = 1280.0, dt = 0.2;  // the receiver's 5 Hz
  const int seeds = 2000;
  std::vector<double> drift2;
  int above = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    GnssAtmosphericError e(p, seed);
    const Eigen::Vector3d start = e.error_ned_m();
    for (int k = 0; k < static_cast<int>(t / dt); ++k) e.step(dt);
    const double d = (e.error_ned_m() - start).head<2>().norm();
    drift2.push_back(d * d);
    above += d > 7.9;
  }
  const double sr2 = 2.0 * p.sigma_horizontal_m * p.sigma_horizontal_m *
                     (1.0 - std::exp(-t / p.correlation_time_s));
  // Mean of drift^2 is 2 s_r^2; its relative standard error over 2000 seeds is 2.2 %.
  EXPECT_NEAR(mean(drift2), 2.0 * sr2, 0.09 * 2.0 * sr2);
  const double p_above = std::exp(-7.9 * 7.9 / (2.0 * sr2));
  EXPECT_NEAR(static_cast<double>(above) / seeds, p_above, 0.045);
  // The paper's 7.9 m is an ordinary outcome of this model, not a tail event.
  EXPECT_GT(p_above, 0.1);
}

TEST(GnssAtmosphericError, StationarySigmaPerAxis) {
  const GnssAtmosphereParams p = atmosphere();
  std::vector<double> n, d;
  for (int seed = 0; seed < 3000; ++seed) {
    GnssAtmosphericError e(p, 1000 + seed);
    for (int k = 0; k < 50; ++k) e.step(10.0);
    n.push_back(e.error_ned_m().x());
    d.push_back(e.error_ned_m().z());
  }
  EXPECT_NEAR(std::sqrt(variance(n)), p.sigma_horizontal_m, 0.05 * p.sigma_horizontal_m);
  EXPECT_NEAR(std::sqrt(variance(d)), p.sigma_vertical_m, 0.05 * p.sigma_vertical_m);
  EXPECT_NEAR(mean(n), 0.0, 0.1 * p.sigma_horizontal_m);
}

TEST(GnssAtmosphericError, ScaleAndOffsetHooks) {
  GnssAtmosphericError a(atmosphere(), 5);
  const Eigen::Vector3d e0 = a.error_ned_m();
  a.set_scale(3.0);
  a.set_offset_ned_m({10.0, 0.0, 0.0});
  EXPECT_NEAR((a.error_ned_m() - (3.0 * e0 + Eigen::Vector3d(10, 0, 0))).norm(), 0.0, 1e-12);
}

TEST(GnssAtmosphericError, SameSeedSameSequence) {
  GnssAtmosphericError a(atmosphere(), 9), b(atmosphere(), 9);
  for (int k = 0; k < 100; ++k) {
    a.step(0.2);
    b.step(0.2);
  }
  EXPECT_EQ(a.error_ned_m(), b.error_ned_m());
}

GnssReceiverParams receiver() {
  return GnssReceiverParams::load(test::load_model("sensors/gnss.yaml").child("receiver"));
}

TEST(GnssReceiverModel, WhiteNoiseAroundTruthPlusAtmosphere) {
  GnssReceiverParams p = receiver();
  p.multipath_sigma_m = 0.0;
  p.satellite_change_rate_hz = 0.0;
  GnssReceiverModel r(p, 3);
  const Eigen::Vector3d truth(100.0, -50.0, -20.0), atm(1.0, 2.0, 3.0);
  std::vector<double> n, d, vn;
  for (int k = 0; k < 50000; ++k) {
    const auto m = r.step(0.2, truth, {2.0, 0.0, 0.0}, atm);
    ASSERT_TRUE(m.has_fix);
    n.push_back(m.p_ned_m.x() - truth.x() - atm.x());
    d.push_back(m.p_ned_m.z() - truth.z() - atm.z());
    vn.push_back(m.v_ned_m_s.x() - 2.0);
  }
  EXPECT_NEAR(mean(n), 0.0, 0.01);
  EXPECT_NEAR(std::sqrt(variance(n)), p.noise_horizontal_m, 0.02 * p.noise_horizontal_m);
  EXPECT_NEAR(std::sqrt(variance(d)), p.noise_vertical_m, 0.02 * p.noise_vertical_m);
  EXPECT_NEAR(std::sqrt(variance(vn)), p.noise_velocity_m_s, 0.02 * p.noise_velocity_m_s);
}

TEST(GnssReceiverModel, TwoReceiversShareTheAtmosphereButNotTheNoise) {
  GnssReceiverParams p = receiver();
  GnssAtmosphericError atm(atmosphere(), 77);
  GnssReceiverModel a(p, 1), b(p, 2);
  std::vector<double> diff, abs_a;
  for (int k = 0; k < 20000; ++k) {
    atm.step(0.2);
    const auto ma = a.step(0.2, kZero, kZero, atm.error_ned_m());
    const auto mb = b.step(0.2, kZero, kZero, atm.error_ned_m());
    diff.push_back(ma.p_ned_m.x() - mb.p_ned_m.x());
    abs_a.push_back(ma.p_ned_m.x());
  }
  // The difference carries only the per-receiver parts: var = 2 (noise^2 + multipath^2).
  const double expect = 2.0 * (p.noise_horizontal_m * p.noise_horizontal_m +
                               p.multipath_sigma_m * p.multipath_sigma_m);
  EXPECT_NEAR(variance(diff), expect, 0.15 * expect);
}

TEST(GnssReceiverModel, ForcedAndRandomOutages) {
  GnssReceiverParams p = receiver();
  GnssReceiverModel forced(p, 1);
  forced.set_forced_outage(true);
  EXPECT_FALSE(forced.step(0.2, kZero, kZero, kZero).has_fix);
  forced.set_forced_outage(false);
  EXPECT_TRUE(forced.step(0.2, kZero, kZero, kZero).has_fix);

  // Alternating renewal process: fraction of time in outage = r d / (1 + r d).
  p.outage_rate_hz = 0.01;
  p.outage_mean_duration_s = 20.0;
  GnssReceiverModel r(p, 2);
  int out = 0;
  const int n = 2'000'000;  // 400000 s at 5 Hz: about 3300 outages
  for (int k = 0; k < n; ++k) out += !r.step(0.2, kZero, kZero, kZero).has_fix;
  const double expect = 0.01 * 20.0 / (1.0 + 0.01 * 20.0);
  EXPECT_NEAR(static_cast<double>(out) / n, expect, 0.1 * expect);
}

TEST(GnssReceiverModel, FewerSatellitesMeanLargerDop) {
  GnssReceiverParams p = receiver();
  p.satellite_change_rate_hz = 1.0;
  GnssReceiverModel r(p, 4);
  double hdop_at_min = 0.0, hdop_at_nominal = 0.0;
  for (int k = 0; k < 100000; ++k) {
    const auto m = r.step(0.2, kZero, kZero, kZero);
    ASSERT_GE(m.satellites_used, p.satellites_min);
    ASSERT_LE(m.satellites_used, p.satellites_nominal);
    EXPECT_NEAR(m.pdop, std::hypot(m.hdop, m.vdop), 1e-12);
    if (m.satellites_used == p.satellites_min) hdop_at_min = m.hdop;
    if (m.satellites_used == p.satellites_nominal) hdop_at_nominal = m.hdop;
  }
  EXPECT_DOUBLE_EQ(hdop_at_nominal, p.hdop_nominal);
  EXPECT_GT(hdop_at_min, hdop_at_nominal);
}

}  // namespace
}  // namespace rig::sensors
