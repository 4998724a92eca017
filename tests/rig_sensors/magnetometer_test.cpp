// Magnetometer: field rotated into the body, noise, disturbance detection.
#include "rig/sensors/magnetometer.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "stats.hpp"

namespace rig::sensors {
namespace {

using test::mean;
using test::variance;

MagnetometerParams params() {
  return MagnetometerParams::load(test::load_model("sensors/magnetometer.yaml"));
}

TEST(MagnetometerModel, YawedNinetyDegreesSeesNorthOnItsLeft) {
  MagnetometerParams p = params();
  p.hard_iron_sigma_gauss = 0.0;
  MagnetometerModel m(p, 1);
  // Yaw +90 deg in NED: body x points east, body y points south.
  const Eigen::Quaterniond q(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  std::vector<double> x, y, z;
  for (int k = 0; k < 20000; ++k) {
    const auto s = m.step(0.01, q);
    EXPECT_FALSE(s.disturbance_detected);
    x.push_back(s.field_body_gauss.x());
    y.push_back(s.field_body_gauss.y());
    z.push_back(s.field_body_gauss.z());
  }
  EXPECT_NEAR(mean(x), p.field_ned_gauss.y(), 1e-4);
  EXPECT_NEAR(mean(y), -p.field_ned_gauss.x(), 1e-4);
  EXPECT_NEAR(mean(z), p.field_ned_gauss.z(), 1e-4);
  const double sigma = p.noise_density_gauss_sqrt_hz / std::sqrt(0.01);
  EXPECT_NEAR(std::sqrt(variance(x)), sigma, 0.03 * sigma);
}

TEST(MagnetometerModel, DisturbanceIsFlaggedAndDetected) {
  const MagnetometerParams p = params();
  MagnetometerModel m(p, 2);
  const Eigen::Quaterniond level = Eigen::Quaterniond::Identity();
  EXPECT_FALSE(m.step(0.01, level).disturbance_active);
  // A field of half the Earth's along the body z axis (a magnet under the frame).
  m.set_disturbance_body_gauss({0.0, 0.0, 0.5 * p.field_ned_gauss.norm()});
  const auto s = m.step(0.01, level);
  EXPECT_TRUE(s.disturbance_active);
  EXPECT_TRUE(s.disturbance_detected);
  m.set_disturbance_body_gauss(Eigen::Vector3d::Zero());
  EXPECT_FALSE(m.step(0.01, level).disturbance_detected);
}

}  // namespace
}  // namespace rig::sensors
