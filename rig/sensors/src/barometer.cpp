#include "rig/sensors/barometer.hpp"

#include <algorithm>
#include <cmath>

namespace rig::sensors {

namespace {
// ISA constants (physics, not tunables).
constexpr double kLapseRateKPerM = 0.0065;
constexpr double kGravityMS2 = 9.80665;
constexpr double kMolarMassKgPerMol = 0.0289644;
constexpr double kGasConstant = 8.3144598;
constexpr double kExponent = kGravityMS2 * kMolarMassKgPerMol / (kGasConstant * kLapseRateKPerM);
}  // namespace

double isa_pressure_pa(double altitude_m, double p0_pa, double t0_k) {
  return p0_pa * std::pow(1.0 - kLapseRateKPerM * altitude_m / t0_k, kExponent);
}

double isa_altitude_m(double pressure_pa, double p0_pa, double t0_k) {
  return t0_k / kLapseRateKPerM * (1.0 - std::pow(pressure_pa / p0_pa, 1.0 / kExponent));
}

BarometerParams BarometerParams::load(const firmware_bridge::params::ParameterNode& n) {
  BarometerParams p;
  p.noise_pa = n.number("noise_pa", 0.0, 1000.0);
  p.drift_random_walk_m_sqrt_s = n.number("drift_random_walk_m_sqrt_s", 0.0, 10.0);
  p.ground_effect_offset_m = n.number("ground_effect_offset_m", -10.0, 10.0);
  p.ground_effect_height_m = n.number("ground_effect_height_m", 0.01, 50.0);
  p.sea_level_pressure_pa = n.number("sea_level_pressure_pa", 80000.0, 120000.0);
  p.sea_level_temperature_k = n.number("sea_level_temperature_k", 200.0, 350.0);
  return p;
}

BarometerModel::BarometerModel(const BarometerParams& p, std::uint64_t seed) : p_(p), rng_(seed) {}

double BarometerModel::ground_effect_m(double height_agl_m, bool rotors_on) const {
  if (!rotors_on) return 0.0;
  const double fade = 1.0 - std::clamp(height_agl_m / p_.ground_effect_height_m, 0.0, 1.0);
  return p_.ground_effect_offset_m * fade;
}

BarometerSample BarometerModel::step(double dt_s, double altitude_m, double height_agl_m,
                                     bool rotors_on) {
  drift_m_ += p_.drift_random_walk_m_sqrt_s * std::sqrt(dt_s) * normal_(rng_) +
              extra_drift_rate_m_s_ * dt_s;
  const double apparent_m = altitude_m + drift_m_ + ground_effect_m(height_agl_m, rotors_on);
  BarometerSample s;
  s.pressure_pa =
      isa_pressure_pa(apparent_m, p_.sea_level_pressure_pa, p_.sea_level_temperature_k) +
      p_.noise_pa * normal_(rng_);
  s.altitude_m =
      isa_altitude_m(s.pressure_pa, p_.sea_level_pressure_pa, p_.sea_level_temperature_k);
  s.drift_m = drift_m_;
  return s;
}

}  // namespace rig::sensors
