#include "firmware_bridge/field_frame/field_frame.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace firmware_bridge::field_frame {
namespace {

constexpr double kPi = std::numbers::pi;
const gnss::Geodetic kAbuDhabi{24.4539, 54.3773, 5.0};

TEST(FieldFrame, EnuWhenXPointsEast) {
  const FieldFrame f(kAbuDhabi, kPi / 2);
  const Eigen::Vector3d ned = f.ned_from_field({1, 2, 3});  // 1 east, 2 north, 3 up
  EXPECT_NEAR(ned.x(), 2, 1e-12);
  EXPECT_NEAR(ned.y(), 1, 1e-12);
  EXPECT_NEAR(ned.z(), -3, 1e-12);
}

TEST(FieldFrame, HeadingConventions) {
  const FieldFrame f(kAbuDhabi, kPi / 2);
  // Facing field x (east) is bearing 90 deg; facing field y (north) is bearing 0.
  EXPECT_NEAR(f.bearing_from_field_yaw(0), kPi / 2, 1e-12);
  EXPECT_NEAR(f.bearing_from_field_yaw(kPi / 2), 0, 1e-12);
  // A level body yawed by psi in the field frame has DJI yaw = bearing.
  for (double psi : {0.0, 0.3, -2.0, 3.0}) {
    const Eigen::Quaterniond q_field(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()));
    const Eigen::Matrix3d r = f.q_ned_frd(q_field).toRotationMatrix();
    const double dji_yaw = std::atan2(r(1, 0), r(0, 0));  // ZYX yaw of FRD in NED
    EXPECT_NEAR(wrap_pi(dji_yaw - f.bearing_from_field_yaw(psi)), 0, 1e-12);
    EXPECT_NEAR(f.field_yaw_from_bearing(f.bearing_from_field_yaw(psi)), wrap_pi(psi), 1e-12);
  }
}

TEST(FieldFrame, NoseDownPitchStaysNoseDown) {
  // Body x forward tilted down by 10 deg: in FRD/NED the forward axis has a positive down
  // component.
  const FieldFrame f(kAbuDhabi, 0.4);
  const Eigen::Quaterniond q_field(
      Eigen::AngleAxisd(0.1745, Eigen::Vector3d::UnitY()));  // FLU +y: nose down
  const Eigen::Vector3d forward_ned = f.q_ned_frd(q_field) * Eigen::Vector3d::UnitX();
  EXPECT_GT(forward_ned.z(), 0.17);
}

TEST(FieldFrame, RoundTripsAttitudePositionAndRates) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    const FieldFrame f(kAbuDhabi, u(rng) * kPi);
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    EXPECT_LT(f.q_field_flu(f.q_ned_frd(q)).angularDistance(q), 1e-9);
    const Eigen::Vector3d p(u(rng) * 50, u(rng) * 50, u(rng) * 20);
    EXPECT_LT((f.field_from_geodetic(f.geodetic_from_field(p)) - p).norm(), 1e-6);
    // The same physical rotation rate seen in FLU and FRD.
    const Eigen::Vector3d w(u(rng), u(rng), u(rng));
    EXPECT_LT((f.q_ned_frd(q) * FieldFrame::frd_from_flu(w) - f.ned_from_field(q * w)).norm(),
              1e-9);
  }
}

TEST(FieldFrame, DistancesOnTheGroundArePreserved) {
  // 100 m along field x is 100 m on the ellipsoid's tangent plane (ECEF distance).
  const FieldFrame f(kAbuDhabi, 1.0);
  const auto a = gnss::ecef_from_geodetic(f.geodetic_from_field({0, 0, 0}));
  const auto b = gnss::ecef_from_geodetic(f.geodetic_from_field({100, 0, 0}));
  EXPECT_NEAR(std::hypot(a.x_m - b.x_m, a.y_m - b.y_m, a.z_m - b.z_m), 100.0, 1e-6);
}

}  // namespace
}  // namespace firmware_bridge::field_frame
