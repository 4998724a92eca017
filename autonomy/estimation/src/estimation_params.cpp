#include "autonomy/estimation/estimation_params.hpp"

#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::estimation {

using firmware_bridge::params::ParameterNode;

EstimationParams load_estimation_params(const ParameterNode& root) {
  EstimationParams p;
  const ParameterNode t = root.child("target_filter");
  p.target.accel_psd_m2_s3 = t.number("accel_psd_m2_s3", 1e-6, 1e4);
  p.target.sigma_base_m = t.number("measurement_sigma_base_m", 1e-4, 100);
  p.target.sigma_per_m = t.number("measurement_sigma_per_m", 0, 10);
  p.target.initial_velocity_sigma_m_s = t.number("initial_velocity_sigma_m_s", 1e-3, 100);
  p.target.gate_chi2 = t.number("gate_chi2", 0.1, 1e6);
  p.target.reinit_after_rejections =
      static_cast<int>(t.integer("reinit_after_rejections", 1, 100000));
  p.target.timeout_s = t.number("timeout_s", 1e-3, 1e4);
  p.target.max_measurement_age_s = t.number("max_measurement_age_s", 0, 100);
  p.target.constant_turn =
      t.choice("motion_model", {"constant_velocity", "constant_turn"}) == "constant_turn";
  p.target.turn_rate_time_constant_s = t.number("turn_rate_time_constant_s", 0.01, 100);
  p.target.turn_rate_baseline_s = t.number("turn_rate_baseline_s", 0.02, 10);
  p.target.turn_rate_max_rad_s = t.number("turn_rate_max_rad_s", 0.0, 10);
  p.target.turn_min_speed_m_s = t.number("turn_min_speed_m_s", 0.0, 100);
  const ParameterNode h = root.child("visual_height");
  p.height.window = static_cast<int>(h.integer("window", 1, 1000));
  p.height.min_samples = static_cast<int>(h.integer("min_samples", 1, p.height.window));
  p.height.time_constant_s = h.number("time_constant_s", 1e-3, 1e4);
  p.height.max_rate_m_s = h.number("max_rate_m_s", 1e-4, 100);
  p.height.gate_m = h.number("gate_m", 1e-3, 100);
  p.height.min_height_above_pattern_m = h.number("min_height_above_pattern_m", 0, 100);
  p.height.min_confidence = h.number("min_confidence", 0, 1);
  return p;
}

EstimationParams load_estimation_params(const std::filesystem::path& path) {
  return load_estimation_params(ParameterNode::load_file(path));
}

}  // namespace autonomy::estimation
