#pragma once
// Parameters of the estimators, loaded from models/autonomy/estimation.yaml.

#include <filesystem>

namespace firmware_bridge::params {
class ParameterNode;
}

namespace autonomy::estimation {

//! Target filter tunables.
struct TargetFilterParams {
  double accel_psd_m2_s3 = 0.5;             //!< white-acceleration spectral density [m^2/s^3]
  double sigma_base_m = 0.05;               //!< measurement sigma at zero distance [m]
  double sigma_per_m = 0.01;                //!< measurement sigma growth with distance [m/m]
  double initial_velocity_sigma_m_s = 6.0;  //!< velocity sigma at initialisation [m/s]
  double gate_chi2 = 13.8;                  //!< Mahalanobis gate, chi^2 with 2 dof [1]
  int reinit_after_rejections = 8;          //!< consecutive rejections that restart the filter [1]
  double timeout_s = 2.0;  //!< without updates for this long the estimate is invalid [s]
  double max_measurement_age_s = 0.3;  //!< older measurements are dropped [s]
  //! Motion model of the prediction: false, constant velocity (the paper's); true,
  //! constant turn rate (the vehicle drives circles), the rate estimated from the
  //! turning of the velocity.
  bool constant_turn = false;
  double turn_rate_time_constant_s = 1.0;  //!< smoothing of the turn-rate estimate [s]
  double turn_rate_baseline_s = 0.5;       //!< heading change measured over this [s]
  double turn_rate_max_rad_s = 0.6;        //!< bound of the turn-rate estimate [rad/s]
  double turn_min_speed_m_s = 1.0;         //!< slower, the heading is noise: no turn [m/s]
};

//! Visual height correction tunables.
struct VisualHeightParams {
  int window = 9;                //!< raw offsets kept for the median [1]
  int min_samples = 3;           //!< samples before the first offset [1]
  double time_constant_s = 1.0;  //!< smoothing time constant [s]
  double max_rate_m_s = 0.5;     //!< largest offset change rate [m/s]
  double gate_m = 0.3;           //!< largest distance of a measurement from the median [m]
  double min_height_above_pattern_m = 1.0;  //!< closer than this the ring is not trusted [m]
  double min_confidence = 0.85;             //!< least detection confidence [1]
};

//! Everything in the estimation YAML.
struct EstimationParams {
  TargetFilterParams target;  //!< target filter
  VisualHeightParams height;  //!< visual height correction
};

//! Reads the file; throws firmware_bridge::params::ParameterError naming file and line.
EstimationParams load_estimation_params(const std::filesystem::path& path);
//! Same from a parsed document.
EstimationParams load_estimation_params(const firmware_bridge::params::ParameterNode& root);

}  // namespace autonomy::estimation
