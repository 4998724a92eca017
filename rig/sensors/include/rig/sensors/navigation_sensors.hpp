#pragma once
// The sensors behind the flight controller's estimate, composed: the MAV's GNSS
// receiver (sharing the arena's atmospheric error), its barometer and the N1's
// fused output (fused_navigation.hpp). One object per MAV; step it at the
// physics rate, it takes a GNSS epoch at the receiver's rate by itself.
//
// Parameters: models/sensors/gnss.yaml (receiver), barometer.yaml and
// fused_navigation.yaml (gnss_epoch_rate_hz and the outcome model).

#include <cstdint>
#include <filesystem>

#include "rig/sensors/barometer.hpp"
#include "rig/sensors/fused_navigation.hpp"
#include "rig/sensors/gnss_error.hpp"

namespace rig::sensors {

struct NavigationSensorParams {
  GnssAtmosphereParams atmosphere{};  //!< the arena's common GNSS error
  GnssReceiverParams receiver{};      //!< the MAV's own receiver
  BarometerParams barometer{};        //!< the N1's barometer
  FusedNavigationParams fused{};      //!< the N1's estimate
  double gnss_epoch_rate_hz = 5.0;    //!< GNSS solutions per second the N1 fuses [Hz]
  //! Reads gnss.yaml, barometer.yaml and fused_navigation.yaml from `sensors_dir`
  //! (models/sensors); throws ParameterError naming file, line and key.
  static NavigationSensorParams load(const std::filesystem::path& sensors_dir);
};

//! What the sensors measure from (truth), in the arena's NED frame.
struct NavigationSensorTruth {
  NavigationTruth state{};    //!< position, velocity, attitude
  double altitude_m = 0.0;    //!< true altitude above the ellipsoid/MSL [m]
  double height_agl_m = 0.0;  //!< height of the rotors above the surface below [m]
  bool rotors_on = false;     //!< the downwash is there (ground effect)
};

class NavigationSensors {
 public:
  //! `atmosphere` is shared by every receiver of the arena and must outlive this.
  NavigationSensors(const NavigationSensorParams& p, GnssAtmosphericError& atmosphere,
                    std::uint64_t seed);
  //! Advances to `t_s` [s] (monotonic) and returns the N1's estimate.
  const FusedNavigation& step(double t_s, const NavigationSensorTruth& truth);
  //! The take-off height reference (the N1 latches it when the motors start).
  void latch_takeoff_reference() { fused_.latch_takeoff_reference(); }
  //! The last estimate.
  const FusedNavigation& estimate() const { return estimate_; }
  //! Fault hooks live on the models themselves.
  GnssReceiverModel& receiver() { return receiver_; }
  BarometerModel& barometer() { return barometer_; }
  GnssAtmosphericError& atmosphere() { return atmosphere_; }

 private:
  GnssAtmosphericError& atmosphere_;
  GnssReceiverModel receiver_;
  BarometerModel barometer_;
  FusedNavigationModel fused_;
  double epoch_period_s_;
  double t_s_ = 0.0;
  double last_epoch_s_ = 0.0;
  bool started_ = false;
  FusedNavigation estimate_{};
};

}  // namespace rig::sensors
