// The exact discretisation of the Gauss-Markov process: stationary variance,
// correlation time and independence of the step size, over long seeded runs.
#include "rig/sensors/gauss_markov.hpp"

#include <gtest/gtest.h>

#include <random>

#include "stats.hpp"

namespace rig::sensors {
namespace {

using test::autocorrelation;
using test::mean;
using test::variance;

TEST(GaussMarkov, StationaryVarianceAndCorrelationTimeOfALongRun) {
  // 1e6 steps of 1 s with tau = 50 s: about 1e4 independent samples, so the
  // variance is known to about 1.5 % (1 sigma); tolerance 6 %.
  const double sigma = 2.0, tau = 50.0;
  GaussMarkov gm(sigma, tau);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n01;
  gm.set(sigma * n01(rng));
  std::vector<double> x(1'000'000);
  for (auto& v : x) v = gm.step(1.0, n01(rng));
  EXPECT_NEAR(mean(x), 0.0, 0.05 * sigma);
  EXPECT_NEAR(variance(x), sigma * sigma, 0.06 * sigma * sigma);
  // Autocorrelation exp(-lag/tau): estimate tau from lags tau/2, tau and 2 tau.
  for (const std::size_t lag : {25u, 50u, 100u}) {
    const double rho = autocorrelation(x, lag);
    const double tau_hat = -static_cast<double>(lag) / std::log(rho);
    EXPECT_NEAR(tau_hat, tau, 0.08 * tau) << "lag " << lag;
  }
}

TEST(GaussMarkov, StatisticsDoNotDependOnTheStepSize) {
  // From x0 = 1 over T = tau, exactly: mean exp(-1), variance sigma^2 (1 - exp(-2)),
  // whether taken in one step or in 1000. 4000 seeds: mean to 0.022 (1 sigma),
  // variance to 2.2 %; tolerances 4 sigma.
  const double sigma = 1.5, tau = 120.0;
  for (const int steps : {1, 10, 1000}) {
    std::vector<double> end;
    for (int seed = 0; seed < 4000; ++seed) {
      GaussMarkov gm(sigma, tau);
      gm.set(1.0);
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> n01;
      for (int k = 0; k < steps; ++k) gm.step(tau / steps, n01(rng));
      end.push_back(gm.value());
    }
    EXPECT_NEAR(mean(end), std::exp(-1.0), 0.09) << steps << " steps";
    EXPECT_NEAR(variance(end), sigma * sigma * (1.0 - std::exp(-2.0)), 0.09 * sigma * sigma)
        << steps << " steps";
  }
}

TEST(GaussMarkov, FromRandomWalkDensity) {
  const GaussMarkov gm = GaussMarkov::from_random_walk(0.1, 200.0);
  EXPECT_DOUBLE_EQ(gm.sigma(), 0.1 * std::sqrt(100.0));
}

TEST(GaussMarkov, RejectsNonPositiveCorrelationTime) {
  EXPECT_THROW(GaussMarkov(1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(GaussMarkov(-1.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rig::sensors
