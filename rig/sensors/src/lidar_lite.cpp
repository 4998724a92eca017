#include "rig/sensors/lidar_lite.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rig::sensors {

LidarLiteParams LidarLiteParams::load(const firmware_bridge::params::ParameterNode& n) {
  LidarLiteParams p;
  p.max_range_m = n.number("max_range_m", 1.0, 100.0);
  p.near_sigma_m = n.number("near_sigma_m", 0.0, 1.0);
  p.far_sigma_m = n.number("far_sigma_m", 0.0, 1.0);
  p.far_threshold_m = n.number("far_threshold_m", 0.0, 100.0);
  p.mean_offset_fraction = n.number("mean_offset_fraction", 0.0, 0.2);
  p.ripple_fraction = n.number("ripple_fraction", 0.0, 0.2);
  p.ripple_period_m = n.number("ripple_period_m", 0.01, 100.0);
  p.nonlinear_range_m = n.number("nonlinear_range_m", 0.0, 10.0);
  p.nonlinear_max_m = n.number("nonlinear_max_m", -1.0, 1.0);
  p.no_return_distance_cm = static_cast<int>(n.integer("no_return_distance_cm", 0, 65535));
  p.sunlight_height_threshold_m = n.number("sunlight_height_threshold_m", 0.0, 100.0);
  p.sunlight_false_rate_hz = n.number("sunlight_false_rate_hz", 0.0, 1000.0);
  p.sunlight_false_min_m = n.number("sunlight_false_min_m", 0.0, 40.0);
  p.sunlight_false_max_m = n.number("sunlight_false_max_m", p.sunlight_false_min_m, 40.0);
  return p;
}

LidarLiteModel::LidarLiteModel(const LidarLiteParams& p, std::uint64_t seed) : p_(p), rng_(seed) {
  unit_offset_fraction_ = p.mean_offset_fraction * (2.0 * uniform_(rng_) - 1.0);
  ripple_phase_rad_ = 2.0 * std::numbers::pi * uniform_(rng_);
}

double LidarLiteModel::sigma_m(double range_m) const {
  return range_m < p_.far_threshold_m ? p_.near_sigma_m : p_.far_sigma_m;
}

double LidarLiteModel::systematic_error_m(double r) const {
  double e = unit_offset_fraction_ * r +
             p_.ripple_fraction * r *
                 std::sin(2.0 * std::numbers::pi * r / p_.ripple_period_m + ripple_phase_rad_);
  if (r < p_.nonlinear_range_m) {
    const double x = 1.0 - r / p_.nonlinear_range_m;
    e += p_.nonlinear_max_m * x * x;
  }
  return e;
}

LidarSample LidarLiteModel::measure(double dt_s, std::optional<double> true_range_m,
                                    double height_agl_m) {
  // Draw every random number on every call so a fault does not shift later draws.
  const double w = normal_(rng_);
  const double u_false = uniform_(rng_);
  const double u_range = uniform_(rng_);
  LidarSample s;
  if (sunlight_ && height_agl_m > p_.sunlight_height_threshold_m &&
      u_false < -std::expm1(-p_.sunlight_false_rate_hz * dt_s)) {
    const double r =
        p_.sunlight_false_min_m + u_range * (p_.sunlight_false_max_m - p_.sunlight_false_min_m);
    s.distance_cm = static_cast<std::uint16_t>(std::lround(r * 100.0));
    s.sunlight_false_return = true;
    return s;
  }
  if (forced_no_return_ || !true_range_m || *true_range_m > p_.max_range_m || *true_range_m < 0.0) {
    s.status = LidarReturn::kNoReturn;
    s.distance_cm = static_cast<std::uint16_t>(p_.no_return_distance_cm);
    return s;
  }
  const double r = *true_range_m;
  const double measured = std::max(0.0, r + systematic_error_m(r) + sigma_m(r) * w);
  s.distance_cm = static_cast<std::uint16_t>(std::clamp(std::lround(measured * 100.0), 0L, 65535L));
  return s;
}

}  // namespace rig::sensors
