#include "rig/sensors/fused_navigation.hpp"

#include <algorithm>
#include <cmath>

namespace rig::sensors {

namespace {
// The N1 holds its GNSS solution valid for a few missed 5 Hz epochs.
constexpr double kGnssStaleS = 1.0;
}  // namespace

FusedNavigationParams FusedNavigationParams::load(const firmware_bridge::params::ParameterNode& n) {
  FusedNavigationParams p;
  p.position_time_constant_s = n.number("position_time_constant_s", 0.0, 100.0);
  p.height_time_constant_s = n.number("height_time_constant_s", 0.0, 100.0);
  p.velocity_sigma_m_s = n.number("velocity_sigma_m_s", 0.0, 10.0);
  p.velocity_time_s = n.number("velocity_time_s", 0.01, 1000.0);
  p.attitude_sigma_rad = n.number("attitude_sigma_rad", 0.0, 1.0);
  p.attitude_time_s = n.number("attitude_time_s", 0.01, 10000.0);
  p.satellites_for_health_1 = static_cast<int>(n.integer("satellites_for_health_1", 0, 64));
  p.satellites_for_health_5 =
      static_cast<int>(n.integer("satellites_for_health_5", p.satellites_for_health_1 + 1, 64));
  return p;
}

FusedNavigationModel::FusedNavigationModel(const FusedNavigationParams& p, std::uint64_t seed)
    : p_(p),
      rng_(seed),
      velocity_error_{GaussMarkov(p.velocity_sigma_m_s, p.velocity_time_s),
                      GaussMarkov(p.velocity_sigma_m_s, p.velocity_time_s),
                      GaussMarkov(p.velocity_sigma_m_s, p.velocity_time_s)},
      attitude_error_{GaussMarkov(p.attitude_sigma_rad, p.attitude_time_s),
                      GaussMarkov(p.attitude_sigma_rad, p.attitude_time_s),
                      GaussMarkov(p.attitude_sigma_rad, p.attitude_time_s)} {
  for (auto& g : velocity_error_) g.set(g.sigma() * normal_(rng_));
  for (auto& g : attitude_error_) g.set(g.sigma() * normal_(rng_));
}

int FusedNavigationModel::gps_health(int satellites) const {
  if (satellites < p_.satellites_for_health_1) return 0;
  const double span = p_.satellites_for_health_5 - p_.satellites_for_health_1;
  const double h = 1.0 + 4.0 * (satellites - p_.satellites_for_health_1) / span;
  return std::clamp(static_cast<int>(std::floor(h)), 1, 5);
}

//! First-order lag gain for a step of `dt_s` with time constant `tau_s` (0: no lag).
static double lag_gain(double dt_s, double tau_s) {
  return tau_s <= 0.0 ? 1.0 : -std::expm1(-dt_s / tau_s);
}

FusedNavigation FusedNavigationModel::step(double dt_s, const NavigationTruth& truth,
                                           const std::optional<GnssMeasurement>& gnss,
                                           const BarometerSample& baro) {
  since_gnss_s_ += dt_s;
  if (gnss && gnss->has_fix) {
    const Eigen::Vector3d measured_error = gnss->p_ned_m - truth.p_ned_m;
    // The filter pulls towards the GNSS error over its time constant, counted
    // from the previous epoch: the estimate follows GNSS drift, not its noise.
    const double k =
        have_position_error_ ? lag_gain(since_gnss_s_, p_.position_time_constant_s) : 1.0;
    position_error_m_ += k * (measured_error - position_error_m_);
    have_position_error_ = true;
    since_gnss_s_ = 0.0;
    last_health_ = gps_health(gnss->satellites_used);
  }
  gnss_valid_ = have_position_error_ && since_gnss_s_ <= kGnssStaleS;
  altitude_m_ = altitude_m_ ? *altitude_m_ + lag_gain(dt_s, p_.height_time_constant_s) *
                                                 (baro.altitude_m - *altitude_m_)
                            : baro.altitude_m;
  if (!takeoff_altitude_m_) takeoff_altitude_m_ = altitude_m_;

  FusedNavigation out;
  Eigen::Vector3d dv, da;
  for (std::size_t i = 0; i < 3; ++i) {
    dv[static_cast<Eigen::Index>(i)] = velocity_error_[i].step(dt_s, normal_(rng_));
    da[static_cast<Eigen::Index>(i)] = attitude_error_[i].step(dt_s, normal_(rng_));
  }
  // Without GNSS the N1 dead-reckons: its position error integrates its velocity
  // error (horizontally; the height stays barometric) until a fix pulls it back.
  if (have_position_error_ && !gnss_valid_) position_error_m_.head<2>() += dv.head<2>() * dt_s;
  out.p_ned_m = truth.p_ned_m + position_error_m_;
  out.v_ned_m_s = truth.v_ned_m_s + dv;
  const double angle = da.norm();
  const Eigen::Quaterniond error = angle > 0.0
                                       ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, da / angle))
                                       : Eigen::Quaterniond::Identity();
  out.q_ned_body = (error * truth.q_ned_body).normalized();
  out.altitude_m = *altitude_m_;
  out.height_above_takeoff_m = *altitude_m_ - *takeoff_altitude_m_;
  out.gnss_valid = gnss_valid_;
  out.gps_health = gnss_valid_ ? last_health_ : 0;
  return out;
}

}  // namespace rig::sensors
