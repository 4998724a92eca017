// The gust process against the theory of an Ornstein-Uhlenbeck process:
// stationary variance sigma^2 and autocorrelation exp(-lag / T), independent of
// the step; seeds reproduce; the clip holds; drag opposes relative motion.
#include "rig/world/wind.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rig::world {
namespace {

WindParams gusty() {
  WindParams p;
  p.steady_world_m_s = {3.0, -1.0, 0.0};
  p.gust_std_horizontal_m_s = 1.5;
  p.gust_std_vertical_m_s = 0.5;
  p.gust_correlation_time_s = 0.5;
  p.max_speed_m_s = 100.0;
  return p;
}

TEST(Wind, GustHasTheStationaryVarianceAndCorrelationOfItsProcess) {
  for (double dt : {0.001, 0.02}) {
    WindModel wind(gusty(), 42);
    const int n = static_cast<int>(std::lround(400.0 / dt));  // 800 correlation times
    const int lag = static_cast<int>(std::lround(0.5 / dt));
    std::vector<double> x(static_cast<std::size_t>(n));
    for (auto& v : x) v = wind.step(dt).x() - 3.0;
    double mean = 0;
    for (double v : x) mean += v;
    mean /= n;
    double var = 0;
    double cov = 0;
    for (int i = 0; i + lag < n; ++i) {
      var += (x[i] - mean) * (x[i] - mean);
      cov += (x[i] - mean) * (x[i + lag] - mean);
    }
    var /= (n - lag);
    cov /= (n - lag);
    // 800 correlation times: sampling error of the variance about 5 %.
    EXPECT_NEAR(var, 1.5 * 1.5, 0.2 * 2.25) << "dt " << dt;
    EXPECT_NEAR(cov / var, std::exp(-1.0), 0.08) << "dt " << dt;
  }
}

TEST(Wind, SameSeedSameGustsOtherSeedOtherGusts) {
  WindModel a(gusty(), 7);
  WindModel b(gusty(), 7);
  WindModel c(gusty(), 8);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d wa = a.step(0.001);
    EXPECT_EQ(wa, b.step(0.001));
    differs = differs || wa != c.step(0.001);
  }
  EXPECT_TRUE(differs);
}

TEST(Wind, SpeedIsClippedToTheLimit) {
  WindParams p = gusty();
  p.steady_world_m_s = {12.0, 0.0, 0.0};
  p.max_speed_m_s = 9.0;
  WindModel wind(p, 1);
  for (int i = 0; i < 5000; ++i) EXPECT_LE(wind.step(0.001).norm(), 9.0 + 1e-12);
}

TEST(Wind, QuadraticDragOpposesTheRelativeAirVelocity) {
  const Eigen::Vector3d f = quadratic_drag_body_n({2.0, -3.0, 0.0}, {0.1, 0.2, 0.3}, 1.2);
  EXPECT_DOUBLE_EQ(f.x(), -0.5 * 1.2 * 0.1 * 4.0);
  EXPECT_DOUBLE_EQ(f.y(), 0.5 * 1.2 * 0.2 * 9.0);
  EXPECT_DOUBLE_EQ(f.z(), 0.0);
}

}  // namespace
}  // namespace rig::world
