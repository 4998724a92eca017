// Barometer: ISA against the standard table, noise, drift and ground effect.
#include "rig/sensors/barometer.hpp"

#include <gtest/gtest.h>

#include "stats.hpp"

namespace rig::sensors {
namespace {

using test::mean;
using test::variance;

BarometerParams params() {
  return BarometerParams::load(test::load_model("sensors/barometer.yaml"));
}

TEST(Isa, StandardAtmosphereTable) {
  // ICAO standard atmosphere: 89875 Pa at 1000 m, 79495 Pa at 2000 m.
  EXPECT_NEAR(isa_pressure_pa(1000.0, 101325.0, 288.15), 89875.0, 2.0);
  EXPECT_NEAR(isa_pressure_pa(2000.0, 101325.0, 288.15), 79495.0, 3.0);
  EXPECT_NEAR(isa_altitude_m(isa_pressure_pa(123.4, 101325.0, 288.15), 101325.0, 288.15), 123.4,
              1e-6);
}

TEST(BarometerModel, WhiteNoiseIsOnePascalAboutEightCentimetres) {
  BarometerParams p = params();
  p.drift_random_walk_m_sqrt_s = 0.0;
  BarometerModel b(p, 1);
  std::vector<double> pa, alt;
  const double p_true = isa_pressure_pa(10.0, p.sea_level_pressure_pa, p.sea_level_temperature_k);
  for (int k = 0; k < 100000; ++k) {
    const auto s = b.step(0.02, 10.0, 10.0, true);
    pa.push_back(s.pressure_pa - p_true);
    alt.push_back(s.altitude_m - 10.0);
  }
  EXPECT_NEAR(mean(pa), 0.0, 0.02);
  EXPECT_NEAR(std::sqrt(variance(pa)), p.noise_pa, 0.02 * p.noise_pa);
  // 1 Pa over rho g = 1.225 * 9.81 = 12.0 Pa/m is 8.3 cm.
  EXPECT_NEAR(std::sqrt(variance(alt)), 0.083, 0.004);
}

TEST(BarometerModel, DriftIsARandomWalkOfAboutOneMetrePerFlight) {
  // Var(drift(T)) = q^2 T; 15 min flights over 1000 seeds, 4.5 % (1 sigma) on the variance.
  const BarometerParams p = params();
  const double flight_s = 900.0, dt = 0.1;
  std::vector<double> drift, drift_half;
  for (int seed = 0; seed < 1000; ++seed) {
    BarometerModel b(p, seed);
    BarometerSample s;
    for (int k = 0; k < static_cast<int>(flight_s / dt); ++k) {
      s = b.step(dt, 0.0, 10.0, true);
      if (k == static_cast<int>(flight_s / dt / 2) - 1) drift_half.push_back(s.drift_m);
    }
    drift.push_back(s.drift_m);
  }
  const double q2 = p.drift_random_walk_m_sqrt_s * p.drift_random_walk_m_sqrt_s;
  EXPECT_NEAR(variance(drift), q2 * flight_s, 0.18 * q2 * flight_s);
  EXPECT_NEAR(variance(drift_half), q2 * flight_s / 2, 0.18 * q2 * flight_s / 2);
  EXPECT_NEAR(std::sqrt(variance(drift)), 1.0, 0.2);  // "about 1 m over a flight"
}

TEST(BarometerModel, GroundEffectFadesToZeroAtItsHeight) {
  BarometerParams p = params();
  p.drift_random_walk_m_sqrt_s = 0.0;
  p.noise_pa = 0.0;
  BarometerModel b(p, 1);
  auto err = [&](double agl, bool rotors) {
    return b.step(0.02, 5.0 + agl, agl, rotors).altitude_m - 5.0 - agl;
  };
  EXPECT_NEAR(err(0.0, true), p.ground_effect_offset_m, 1e-6);
  EXPECT_NEAR(err(p.ground_effect_height_m / 2, true), p.ground_effect_offset_m / 2, 1e-6);
  EXPECT_NEAR(err(p.ground_effect_height_m, true), 0.0, 1e-6);
  EXPECT_NEAR(err(10.0, true), 0.0, 1e-6);
  EXPECT_NEAR(err(0.0, false), 0.0, 1e-6);
}

TEST(BarometerModel, DriftRampHook) {
  BarometerParams p = params();
  p.drift_random_walk_m_sqrt_s = 0.0;
  BarometerModel b(p, 1);
  b.set_drift_rate_m_s(0.01);
  BarometerSample s;
  for (int k = 0; k < 1000; ++k) s = b.step(0.1, 0.0, 10.0, false);
  EXPECT_NEAR(s.drift_m, 1.0, 1e-9);
}

}  // namespace
}  // namespace rig::sensors
