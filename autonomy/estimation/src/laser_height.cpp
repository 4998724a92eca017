#include "autonomy/estimation/laser_height.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::estimation {

namespace {
constexpr double kMaxWeightedGapS = 0.1;  // a LIDAR sampling period, generously
}

LaserHeightParams LaserHeightParams::load(const firmware_bridge::params::ParameterNode& n) {
  LaserHeightParams p;
  p.min_range_m = n.number("min_range_m", 0.0, 100.0);
  p.max_range_m = n.number("max_range_m", p.min_range_m, 100.0);
  p.mount_depth_m = n.number("mount_depth_m", -2.0, 2.0);
  p.gate_m = n.number("gate_m", 0.01, 100.0);
  p.drift_rate_m_s = n.number("drift_rate_m_s", 0.0, 10.0);
  p.time_constant_s = n.number("time_constant_s", 0.001, 1000.0);
  p.relock_samples = static_cast<int>(n.integer("relock_samples", 2, 10000));
  p.relock_spread_m = n.number("relock_spread_m", 0.001, 10.0);
  p.relock_max_height_m = n.number("relock_max_height_m", 0.0, 100.0);
  p.relock_motion_tolerance_m = n.number("relock_motion_tolerance_m", 0.001, 10.0);
  p.relock_max_jump_m = n.number("relock_max_jump_m", 0.01, 100.0);
  p.payload_reach_m = n.number("payload_reach_m", 0.0, 5.0);
  return p;
}

bool LaserHeightCorrection::relock_agrees() const {
  if (static_cast<int>(candidates_.size()) < params_.relock_samples) return false;
  std::vector<double> offsets;
  for (const Candidate& c : candidates_) offsets.push_back(c.offset_m);
  std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
  const double median = offsets[offsets.size() / 2];
  for (const Candidate& c : candidates_)
    if (std::fabs(c.offset_m - median) > params_.relock_spread_m) return false;
  // The laser's height must have moved as the barometer's and as the commanded climb.
  const Candidate& first = candidates_.front();
  const Candidate& last = candidates_.back();
  const double laser_moved = last.laser_height_m - first.laser_height_m;
  const double baro_moved = last.baro_height_m - first.baro_height_m;
  double commanded_moved = 0;
  for (std::size_t i = 1; i < candidates_.size(); ++i)
    commanded_moved += candidates_[i - 1].commanded_climb_m_s *
                       (candidates_[i].stamp_s - candidates_[i - 1].stamp_s);
  const double tol = params_.relock_motion_tolerance_m;
  if (std::fabs(laser_moved - baro_moved) > tol) return false;
  if (std::fabs(laser_moved - commanded_moved) > tol + std::fabs(baro_moved - commanded_moved))
    return false;
  return first.laser_height_m <= params_.relock_max_height_m &&
         last.laser_height_m <= params_.relock_max_height_m;
}

LaserUpdate LaserHeightCorrection::update(const LaserRange& m) {
  last_laser_height_m_ = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Quaterniond q(m.q_body_to_ned_wxyz[0], m.q_body_to_ned_wxyz[1],
                             m.q_body_to_ned_wxyz[2], m.q_body_to_ned_wxyz[3]);
  if (!std::isfinite(m.stamp_s) || !std::isfinite(m.range_m) || !std::isfinite(m.baro_height_m) ||
      !std::isfinite(m.commanded_climb_m_s) || !q.coeffs().allFinite() || q.norm() < 0.5)
    return LaserUpdate::kInvalid;
  // The body's down axis in NED: its z component is the cosine of the tilt.
  const double down_z = (q.normalized() * Eigen::Vector3d::UnitZ()).z();
  if (down_z < 0.5) return LaserUpdate::kInvalid;  // tilted past 60 deg: not the ground
  const double vertical_m = m.range_m * down_z;
  if (!m.valid_return || vertical_m < params_.min_range_m || vertical_m > params_.max_range_m)
    return LaserUpdate::kOutOfRange;
  if (payload_hanging_ && m.range_m < params_.payload_reach_m) return LaserUpdate::kOutOfRange;
  const double laser_height_m = vertical_m + params_.mount_depth_m * down_z;
  last_laser_height_m_ = laser_height_m;
  const double raw_offset = laser_height_m - m.baro_height_m;

  const double gate =
      params_.gate_m + params_.drift_rate_m_s * std::max(0.0, m.stamp_s - last_accepted_s_);
  if (valid_ && std::fabs(raw_offset - offset_m_) <= gate) {
    // One range after a long gap weighs as one after a sampling period: its noise
    // must not replace the offset in one step.
    const double dt = std::clamp(m.stamp_s - last_accepted_s_, 0.0, kMaxWeightedGapS);
    offset_m_ += (1.0 - std::exp(-dt / params_.time_constant_s)) * (raw_offset - offset_m_);
    last_accepted_s_ = m.stamp_s;
    candidates_.clear();
    return LaserUpdate::kAccepted;
  }
  ++rejected_;
  candidates_.push_back(
      {m.stamp_s, raw_offset, laser_height_m, m.baro_height_m, m.commanded_climb_m_s});
  while (static_cast<int>(candidates_.size()) > params_.relock_samples) candidates_.pop_front();
  if (!relock_agrees()) return LaserUpdate::kInconsistent;
  std::vector<double> offsets;
  for (const Candidate& c : candidates_) offsets.push_back(c.offset_m);
  std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
  const double relocked = offsets[offsets.size() / 2];
  if (valid_ && std::fabs(relocked - offset_m_) > params_.relock_max_jump_m) {
    candidates_.clear();
    return LaserUpdate::kInconsistent;
  }
  offset_m_ = relocked;
  valid_ = true;
  last_accepted_s_ = m.stamp_s;
  candidates_.clear();
  return LaserUpdate::kRelocked;
}

}  // namespace autonomy::estimation
