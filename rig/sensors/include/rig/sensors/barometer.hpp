#pragma once
// Barometer: ISA pressure of the true altitude, white noise in pascal, a
// random-walk drift in metres (about 1 m over a flight) and the rotor
// downwash ground effect that fades to zero at a height above ground
// (as ArduPilot's SITL does). Parameters: models/sensors/barometer.yaml.

#include <cstdint>
#include <random>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::sensors {

struct BarometerParams {
  double noise_pa = 1.0;                      //!< white noise [Pa] RMS per sample
  double drift_random_walk_m_sqrt_s = 0.033;  //!< drift density [m/sqrt(s)]
  double ground_effect_offset_m = -0.3;       //!< altitude error on the ground with rotors on [m]
  double ground_effect_height_m = 2.0;      //!< height above ground where it has faded to zero [m]
  double sea_level_pressure_pa = 101325.0;  //!< ISA sea-level pressure [Pa]
  double sea_level_temperature_k = 288.15;  //!< ISA sea-level temperature [K]
  static BarometerParams load(const firmware_bridge::params::ParameterNode& node);
};

struct BarometerSample {
  double pressure_pa = 0.0;  //!< static pressure [Pa]
  double altitude_m = 0.0;   //!< ISA pressure altitude of pressure_pa [m]
  double drift_m = 0.0;      //!< drift part of the error (truth, for logs) [m]
};

//! ISA troposphere: pressure at `altitude_m` and its inverse.
double isa_pressure_pa(double altitude_m, double p0_pa, double t0_k);
double isa_altitude_m(double pressure_pa, double p0_pa, double t0_k);

class BarometerModel {
 public:
  BarometerModel(const BarometerParams& p, std::uint64_t seed);
  //! Advances by `dt_s` [s]; `altitude_m` true altitude, `height_agl_m` above the
  //! surface under the rotors, `rotors_on` whether the downwash is there.
  BarometerSample step(double dt_s, double altitude_m, double height_agl_m, bool rotors_on);
  //! Ground-effect altitude error at a height above ground [m].
  double ground_effect_m(double height_agl_m, bool rotors_on) const;
  //! Fault hook: an extra drift rate [m/s] (barometer drift ramp).
  void set_drift_rate_m_s(double rate) { extra_drift_rate_m_s_ = rate; }

 private:
  BarometerParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double drift_m_ = 0.0;
  double extra_drift_rate_m_s_ = 0.0;
};

}  // namespace rig::sensors
