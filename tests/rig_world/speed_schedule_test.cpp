// The speed schedule: distance equals the integral of speed, ramps respect the
// acceleration limit, targets hold between ramps.
#include "rig/world/speed_schedule.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace rig::world {
namespace {

TEST(SpeedSchedule, DistanceIsTheIntegralOfSpeed) {
  SpeedSchedule s({0.0, 360.0, 720.0}, {4.16667, 2.77778, 1.38889}, 0.5);
  double integral = 0.0;
  const double dt = 0.001;
  for (int i = 0; i < 800000; ++i) {
    const double t = i * dt;
    integral += 0.5 * (s.speed_m_s(t) + s.speed_m_s(t + dt)) * dt;  // trapezoid
  }
  EXPECT_NEAR(s.distance_m(800.0), integral, 1e-6);
  EXPECT_NEAR(s.distance_m(360.0), 4.16667 * 360.0, 1e-9);
}

TEST(SpeedSchedule, RampsAtTheLimitThenHoldsTheTarget) {
  SpeedSchedule s({0.0, 480.0}, {4.16667, 2.77778}, 0.5);
  EXPECT_DOUBLE_EQ(s.speed_m_s(479.9), 4.16667);
  EXPECT_NEAR(s.speed_m_s(481.0), 4.16667 - 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(s.speed_m_s(484.0), 2.77778);
  EXPECT_DOUBLE_EQ(s.target_m_s(484.0), 2.77778);
  for (double t = 470.0; t < 490.0; t += 0.01) {
    EXPECT_LE(std::abs(s.speed_m_s(t + 0.01) - s.speed_m_s(t)), 0.5 * 0.01 + 1e-12);
  }
}

TEST(SpeedSchedule, RejectsBadSchedules) {
  EXPECT_THROW(SpeedSchedule({0.0, 10.0}, {1.0}, 0.5), std::invalid_argument);
  EXPECT_THROW(SpeedSchedule({1.0}, {1.0}, 0.5), std::invalid_argument);
  EXPECT_THROW(SpeedSchedule({0.0, 0.0}, {1.0, 2.0}, 0.5), std::invalid_argument);
  EXPECT_THROW(SpeedSchedule({0.0}, {1.0}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace rig::world
