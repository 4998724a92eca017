#pragma once
// Garmin LIDAR-Lite v3 range error model, given the true range of the ray cast
// (done by the world): accuracy by range as the datasheet gives it, a per-unit
// mean offset and ripple, nonlinearity below 1 m, 1 cm resolution, what it
// reports with no return, and the paper's sunlight fault: above a height
// threshold, at a rate, low but valid-looking ranges.
// Parameters: models/sensors/lidar_lite_v3.yaml.

#include <cstdint>
#include <optional>
#include <random>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::sensors {

struct LidarLiteParams {
  double max_range_m = 40.0;                 //!< longest range with a return [m]
  double near_sigma_m = 0.025;               //!< 1-sigma error below the far threshold [m]
  double far_sigma_m = 0.10;                 //!< 1-sigma error at and beyond it [m]
  double far_threshold_m = 5.0;              //!< range where accuracy changes [m]
  double mean_offset_fraction = 0.01;        //!< per-unit mean error, uniform in +-this x range
  double ripple_fraction = 0.01;             //!< ripple amplitude as a fraction of range
  double ripple_period_m = 1.7;              //!< ripple period over range [m] (assumption)
  double nonlinear_range_m = 1.0;            //!< below this range the error is nonlinear [m]
  double nonlinear_max_m = 0.05;             //!< extra error at zero range [m] (assumption)
  int no_return_distance_cm = 1;             //!< distance register with no return [cm]
  double sunlight_height_threshold_m = 6.0;  //!< height above which sunlight corrupts [m]
  double sunlight_false_rate_hz = 5.0;       //!< rate of false returns while corrupted [1/s]
  double sunlight_false_min_m = 0.3;         //!< shortest false range [m]
  double sunlight_false_max_m = 3.0;         //!< longest false range [m]
  static LidarLiteParams load(const firmware_bridge::params::ParameterNode& node);
};

enum class LidarReturn : std::uint8_t { kOk, kNoReturn };

struct LidarSample {
  std::uint16_t distance_cm = 0;          //!< the distance register [cm]
  LidarReturn status = LidarReturn::kOk;  //!< kNoReturn: status bit 3 (invalid signal) set
  bool sunlight_false_return = false;     //!< truth: this range is a sunlight artefact
};

class LidarLiteModel {
 public:
  LidarLiteModel(const LidarLiteParams& p, std::uint64_t seed);
  //! One measurement taken `dt_s` after the previous one. `true_range_m` empty when
  //! the ray hits nothing; `height_agl_m` the sensor's height above ground.
  LidarSample measure(double dt_s, std::optional<double> true_range_m, double height_agl_m);
  //! Fault/environment hook: bright sunlight on the receiver.
  void set_sunlight(bool on) { sunlight_ = on; }
  //! Fault hook: no return whatever the target.
  void set_forced_no_return(bool on) { forced_no_return_ = on; }
  //! Systematic error at a true range (mean offset, ripple, nonlinearity) [m].
  double systematic_error_m(double range_m) const;
  //! Random 1-sigma error at a true range [m].
  double sigma_m(double range_m) const;

 private:
  LidarLiteParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double unit_offset_fraction_;  // this unit's mean offset, drawn once
  double ripple_phase_rad_;      // this unit's ripple phase, drawn once
  bool sunlight_ = false;
  bool forced_no_return_ = false;
};

}  // namespace rig::sensors
