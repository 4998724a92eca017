// IMU error model with the ADIS16448-class defaults of models/: white noise
// from the density, bias Gauss-Markov from the random walk, turn-on bias.
#include "rig/sensors/imu.hpp"

#include <gtest/gtest.h>

#include "stats.hpp"

namespace rig::sensors {
namespace {

const Eigen::Vector3d kZero = Eigen::Vector3d::Zero();

using test::autocorrelation;
using test::mean;
using test::variance;

ImuParams params() {
  return ImuParams::load(test::load_model("sensors/imu_adis16448.yaml"));
}

TEST(ImuModel, DefaultsAreTheSpecsAdis16448Values) {
  const ImuParams p = params();
  EXPECT_DOUBLE_EQ(p.gyro.noise_density, 3.39e-4);
  EXPECT_DOUBLE_EQ(p.gyro.bias_random_walk, 3.88e-5);
  EXPECT_DOUBLE_EQ(p.accelerometer.bias_correlation_time_s, 300.0);
  EXPECT_DOUBLE_EQ(p.accelerometer.turn_on_bias_sigma, 0.196);
}

TEST(ImuModel, WhiteNoiseSigmaIsDensityOverRootDt) {
  ImuParams p = params();
  p.gyro.bias_random_walk = p.accelerometer.bias_random_walk = 0.0;
  p.gyro.turn_on_bias_sigma = p.accelerometer.turn_on_bias_sigma = 0.0;
  for (const double dt : {0.001, 0.01}) {
    ImuModel imu(p, 3);
    std::vector<double> gx, az;
    for (int k = 0; k < 100000; ++k) {
      const auto s = imu.step(dt, {0.1, 0.0, 0.0}, {0.0, 0.0, -9.81});
      gx.push_back(s.omega_body_rad_s.x() - 0.1);
      az.push_back(s.specific_force_body_m_s2.z() + 9.81);
    }
    EXPECT_NEAR(std::sqrt(variance(gx)), p.gyro.noise_density / std::sqrt(dt),
                0.02 * p.gyro.noise_density / std::sqrt(dt));
    EXPECT_NEAR(std::sqrt(variance(az)), p.accelerometer.noise_density / std::sqrt(dt),
                0.02 * p.accelerometer.noise_density / std::sqrt(dt));
    EXPECT_NEAR(mean(gx), 0.0, 5.0 * p.gyro.noise_density / std::sqrt(dt) / std::sqrt(1e5));
  }
}

TEST(ImuModel, BiasGrowsLikeTheRandomWalkThenSaturatesAtItsCorrelationTime) {
  // From b(0) = 0: Var b(T) = (q^2 tau / 2)(1 - exp(-2T/tau)), about q^2 T for T << tau.
  ImuParams p = params();
  p.gyro.noise_density = p.accelerometer.noise_density = 0.0;
  p.gyro.turn_on_bias_sigma = p.accelerometer.turn_on_bias_sigma = 0.0;
  const double q = p.gyro.bias_random_walk, tau = p.gyro.bias_correlation_time_s;
  const double dt = 1.0;
  std::vector<double> at_100, at_tau;
  for (int seed = 0; seed < 2000; ++seed) {
    ImuModel imu(p, seed);
    for (int k = 1; k <= static_cast<int>(tau); ++k) {
      imu.step(dt, kZero, kZero);
      if (k == 100) at_100.push_back(imu.gyro().bias().x());
    }
    at_tau.push_back(imu.gyro().bias().x());
  }
  auto expect = [&](double t) { return q * q * tau / 2.0 * (1.0 - std::exp(-2.0 * t / tau)); };
  // 2000 seeds: 3.2 % (1 sigma) on a variance; 4 sigma.
  EXPECT_NEAR(variance(at_100), expect(100.0), 0.13 * expect(100.0));
  EXPECT_NEAR(variance(at_tau), expect(tau), 0.13 * expect(tau));
  EXPECT_NEAR(variance(at_100), q * q * 100.0, 0.2 * q * q * 100.0);
}

TEST(ImuModel, AccelerometerBiasCorrelationTime) {
  ImuParams p = params();
  p.gyro.noise_density = p.accelerometer.noise_density = 0.0;
  p.accelerometer.turn_on_bias_sigma = 0.0;
  ImuModel imu(p, 8);
  std::vector<double> b;
  for (int k = 0; k < 600000; ++k) {  // 2000 correlation times at 1 s
    imu.step(1.0, kZero, kZero);
    b.push_back(imu.accelerometer().bias().y());
  }
  const double tau = p.accelerometer.bias_correlation_time_s;
  const double tau_hat = -tau / std::log(autocorrelation(b, static_cast<std::size_t>(tau)));
  EXPECT_NEAR(tau_hat, tau, 0.1 * tau);
  const double sigma = p.accelerometer.bias_random_walk * std::sqrt(tau / 2.0);
  EXPECT_NEAR(std::sqrt(variance(b)), sigma, 0.06 * sigma);
}

TEST(ImuModel, TurnOnBiasVariesBetweenPowerUpsAndIsConstantWithin) {
  const ImuParams p = params();
  std::vector<double> g;
  for (int seed = 0; seed < 4000; ++seed) g.push_back(ImuModel(p, seed).gyro().bias().z());
  EXPECT_NEAR(std::sqrt(variance(g)), p.gyro.turn_on_bias_sigma, 0.05 * p.gyro.turn_on_bias_sigma);
  ImuModel imu(p, 1);
  const double b0 = imu.accelerometer().bias().x();
  for (int k = 0; k < 100; ++k) imu.step(0.01, kZero, kZero);
  // One second of random walk moves it by about 6e-3, far less than the 0.196 sigma.
  EXPECT_NEAR(imu.accelerometer().bias().x(), b0, 0.03);
}

}  // namespace
}  // namespace rig::sensors
