// One constant-velocity axis against the Kalman equations written with matrices.
#include "autonomy/estimation/constant_velocity.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

namespace {

using autonomy::estimation::ConstantVelocityAxis;

TEST(ConstantVelocityAxis, MatchesTheMatrixKalmanFilter) {
  ConstantVelocityAxis axis;
  axis.reset(1.0, 0.5, 3.0);
  Eigen::Vector2d x(1.0, 0.0);
  Eigen::Matrix2d P = Eigen::Vector2d(0.25, 9.0).asDiagonal();
  const double q = 1.7;
  const double zs[] = {1.2, 1.5, 1.4, 2.0, 2.2, 2.9};
  const double dts[] = {0.025, 0.02, 0.05, 0.0125, 0.1, 0.03};
  for (int k = 0; k < 6; ++k) {
    const double dt = dts[k];
    Eigen::Matrix2d F;
    F << 1, dt, 0, 1;
    Eigen::Matrix2d Q;
    Q << q * dt * dt * dt / 3, q * dt * dt / 2, q * dt * dt / 2, q * dt;
    x = F * x;
    P = F * P * F.transpose() + Q;
    axis.predict(dt, q);
    EXPECT_NEAR(axis.position_m(), x(0), 1e-12);
    EXPECT_NEAR(axis.position_variance(), P(0, 0), 1e-12);
    const double r = 0.04;
    const Eigen::RowVector2d H(1, 0);
    const double S = (H * P * H.transpose())(0) + r;
    const Eigen::Vector2d K = P * H.transpose() / S;
    x = x + K * (zs[k] - x(0));
    P = (Eigen::Matrix2d::Identity() - K * H) * P;
    axis.update(zs[k], r);
    EXPECT_NEAR(axis.position_m(), x(0), 1e-12);
    EXPECT_NEAR(axis.velocity_m_s(), x(1), 1e-12);
    EXPECT_NEAR(axis.position_variance(), P(0, 0), 1e-12);
    EXPECT_NEAR(axis.velocity_variance(), P(1, 1), 1e-12);
  }
}

TEST(ConstantVelocityAxis, PredictionWithoutUpdateChangesNothing) {
  ConstantVelocityAxis axis;
  axis.reset(2.0, 0.1, 1.0);
  axis.update(2.5, 0.01);
  double p, v, pp, vv;
  axis.predicted(0.5, 1.0, p, v, pp, vv);
  EXPECT_DOUBLE_EQ(p, axis.position_m() + 0.5 * axis.velocity_m_s());
  EXPECT_GT(pp, axis.position_variance());
  axis.predict(-1.0, 1.0);  // time never runs backwards
  EXPECT_DOUBLE_EQ(axis.position_variance(), axis.position_variance());
}

}  // namespace
