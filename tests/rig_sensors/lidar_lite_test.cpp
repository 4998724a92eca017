// LIDAR-Lite v3 range model: accuracy by range, resolution, nonlinearity,
// no return, and the sunlight fault only above its threshold.
#include "rig/sensors/lidar_lite.hpp"

#include <gtest/gtest.h>

#include "stats.hpp"

namespace rig::sensors {
namespace {

using test::mean;
using test::variance;

LidarLiteParams params() {
  return LidarLiteParams::load(test::load_model("sensors/lidar_lite_v3.yaml"));
}

LidarLiteParams ideal() {
  LidarLiteParams p = params();
  p.near_sigma_m = p.far_sigma_m = 0.0;
  p.mean_offset_fraction = p.ripple_fraction = 0.0;
  p.nonlinear_max_m = 0.0;
  return p;
}

std::vector<double> ranges_m(LidarLiteModel& l, double r, int n) {
  std::vector<double> out;
  for (int k = 0; k < n; ++k) out.push_back(l.measure(0.01, r, r).distance_cm / 100.0);
  return out;
}

TEST(LidarLiteModel, AccuracyByRangeAsTheDatasheetGivesIt) {
  const LidarLiteParams p = params();
  for (const double r : {2.0, 4.0, 8.0, 20.0}) {
    LidarLiteModel l(p, 7);
    const auto x = ranges_m(l, r, 40000);
    const double sigma = r < p.far_threshold_m ? p.near_sigma_m : p.far_sigma_m;
    // Quantisation to 1 cm adds 1/12 cm^2 of variance.
    const double expect = std::sqrt(sigma * sigma + 1e-4 / 12.0);
    EXPECT_NEAR(std::sqrt(variance(x)), expect, 0.03 * expect) << r;
    // Mean error within the datasheet's +-1 % mean +-1 % ripple.
    EXPECT_LE(std::abs(mean(x) - r), 0.02 * r + 0.005) << r;
    EXPECT_NEAR(mean(x) - r, l.systematic_error_m(r), 0.002 + 4 * sigma / 200.0) << r;
  }
}

TEST(LidarLiteModel, ResolutionIsOneCentimetre) {
  LidarLiteModel l(ideal(), 1);
  EXPECT_EQ(l.measure(0.01, 3.004, 3.0).distance_cm, 300);
  EXPECT_EQ(l.measure(0.01, 3.006, 3.0).distance_cm, 301);
  EXPECT_EQ(l.measure(0.01, 12.345, 3.0).distance_cm, 1235);  // 1234.5 rounds up (half away)
}

TEST(LidarLiteModel, NonlinearBelowOneMetre) {
  LidarLiteParams p = ideal();
  p.nonlinear_max_m = 0.05;
  LidarLiteModel l(p, 1);
  EXPECT_NEAR(l.systematic_error_m(0.0), 0.05, 1e-12);
  EXPECT_NEAR(l.systematic_error_m(0.5), 0.05 * 0.25, 1e-12);
  EXPECT_NEAR(l.systematic_error_m(1.0), 0.0, 1e-12);
  EXPECT_NEAR(l.systematic_error_m(3.0), 0.0, 1e-12);
  EXPECT_EQ(l.measure(0.01, 0.5, 0.5).distance_cm, 51);  // 0.5125 m
}

TEST(LidarLiteModel, NoReturnReportsItsRegisterValueAndStatus) {
  const LidarLiteParams p = params();
  LidarLiteModel l(p, 1);
  for (const auto r : {std::optional<double>{}, std::optional<double>{p.max_range_m + 0.5}}) {
    const auto s = l.measure(0.01, r, 10.0);
    EXPECT_EQ(s.status, LidarReturn::kNoReturn);
    EXPECT_EQ(s.distance_cm, p.no_return_distance_cm);
  }
  l.set_forced_no_return(true);
  EXPECT_EQ(l.measure(0.01, 2.0, 2.0).status, LidarReturn::kNoReturn);
}

TEST(LidarLiteModel, SunlightFaultGivesLowValidRangesOnlyAboveItsThreshold) {
  const LidarLiteParams p = params();
  LidarLiteModel l(p, 11);
  l.set_sunlight(true);
  const double dt = 0.01;  // 100 Hz
  const int n = 200000;
  int false_below = 0, false_above = 0;
  for (int k = 0; k < n; ++k) {
    const double h = p.sunlight_height_threshold_m - 0.5;
    false_below += l.measure(dt, h, h).sunlight_false_return;
  }
  for (int k = 0; k < n; ++k) {
    const double h = p.sunlight_height_threshold_m + 2.0;
    const auto s = l.measure(dt, h, h);
    if (!s.sunlight_false_return) continue;
    ++false_above;
    // Valid-looking: status OK and a plausible range, but far below the truth.
    EXPECT_EQ(s.status, LidarReturn::kOk);
    EXPECT_GE(s.distance_cm, std::lround(p.sunlight_false_min_m * 100));
    EXPECT_LE(s.distance_cm, std::lround(p.sunlight_false_max_m * 100));
    EXPECT_LT(s.distance_cm, h * 100.0 / 2);
  }
  EXPECT_EQ(false_below, 0);
  // Poisson rate: probability 1 - exp(-rate dt) per sample; about 9750 events, 1 % (1 sigma).
  const double expect = n * -std::expm1(-p.sunlight_false_rate_hz * dt);
  EXPECT_NEAR(false_above, expect, 0.05 * expect);
  // Without sunlight, nothing.
  l.set_sunlight(false);
  for (int k = 0; k < 10000; ++k) EXPECT_FALSE(l.measure(dt, 10.0, 10.0).sunlight_false_return);
}

TEST(LidarLiteModel, UnitsDifferInTheirMeanOffsetButEachIsRepeatable) {
  const LidarLiteParams p = params();
  LidarLiteModel a(p, 1), b(p, 2), a2(p, 1);
  EXPECT_NE(a.systematic_error_m(10.0), b.systematic_error_m(10.0));
  EXPECT_EQ(a.systematic_error_m(10.0), a2.systematic_error_m(10.0));
  EXPECT_EQ(a.measure(0.01, 10.0, 10.0).distance_cm, a2.measure(0.01, 10.0, 10.0).distance_cm);
}

}  // namespace
}  // namespace rig::sensors
