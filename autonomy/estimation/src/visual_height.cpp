#include "autonomy/estimation/visual_height.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace autonomy::estimation {

double VisualHeightCorrection::median() const {
  std::vector<double> v(window_.begin(), window_.end());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

HeightUpdate VisualHeightCorrection::update(const VisualHeightMeasurement& m) {
  if (!std::isfinite(m.stamp_s) || !std::isfinite(m.body_height_above_pattern_m) ||
      !std::isfinite(m.baro_height_m)) {
    return HeightUpdate::kRejectedInvalid;
  }
  if (!m.ring_measured) return HeightUpdate::kRejectedNoRing;
  if (m.confidence < params_.min_confidence) return HeightUpdate::kRejectedConfidence;
  if (m.body_height_above_pattern_m < params_.min_height_above_pattern_m) {
    return HeightUpdate::kRejectedTooClose;
  }
  const double raw = pattern_height_m_ + m.body_height_above_pattern_m - m.baro_height_m;
  window_.push_back(raw);
  while (static_cast<int>(window_.size()) > params_.window) window_.pop_front();
  if (static_cast<int>(window_.size()) < params_.min_samples) return HeightUpdate::kWaiting;
  const double med = median();
  if (!valid_) {
    offset_m_ = med;
    valid_ = true;
    last_s_ = m.stamp_s;
    return HeightUpdate::kAccepted;
  }
  if (std::fabs(raw - med) > params_.gate_m) {
    ++outliers_;
    return HeightUpdate::kRejectedOutlier;
  }
  const double dt = std::max(0.0, m.stamp_s - last_s_);
  last_s_ = std::max(last_s_, m.stamp_s);
  // Follow the median (not the raw value): noise and single outliers average out.
  const double alpha = 1.0 - std::exp(-dt / params_.time_constant_s);
  const double max_step = params_.max_rate_m_s * dt;
  offset_m_ += std::clamp(alpha * (med - offset_m_), -max_step, max_step);
  return HeightUpdate::kAccepted;
}

}  // namespace autonomy::estimation
