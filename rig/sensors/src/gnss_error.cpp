#include "rig/sensors/gnss_error.hpp"

#include <algorithm>
#include <cmath>

namespace rig::sensors {

using firmware_bridge::params::ParameterNode;

GnssAtmosphereParams GnssAtmosphereParams::load(const ParameterNode& n) {
  GnssAtmosphereParams p;
  p.sigma_horizontal_m = n.number("sigma_horizontal_m", 0.0, 100.0);
  p.sigma_vertical_m = n.number("sigma_vertical_m", 0.0, 100.0);
  p.correlation_time_s = n.number("correlation_time_s", 1.0, 1e6);
  return p;
}

GnssAtmosphericError::GnssAtmosphericError(const GnssAtmosphereParams& p, std::uint64_t seed)
    : rng_(seed),
      north_(p.sigma_horizontal_m, p.correlation_time_s),
      east_(p.sigma_horizontal_m, p.correlation_time_s),
      down_(p.sigma_vertical_m, p.correlation_time_s) {
  north_.set(p.sigma_horizontal_m * normal_(rng_));
  east_.set(p.sigma_horizontal_m * normal_(rng_));
  down_.set(p.sigma_vertical_m * normal_(rng_));
}

void GnssAtmosphericError::step(double dt_s) {
  north_.step(dt_s, normal_(rng_));
  east_.step(dt_s, normal_(rng_));
  down_.step(dt_s, normal_(rng_));
}

void GnssAtmosphericError::advance_to(double t_s) {
  if (t_s <= t_s_) return;
  step(t_s - t_s_);
  t_s_ = t_s;
}

Eigen::Vector3d GnssAtmosphericError::error_ned_m() const {
  return scale_ * Eigen::Vector3d(north_.value(), east_.value(), down_.value()) + offset_ned_m_;
}

GnssReceiverParams GnssReceiverParams::load(const ParameterNode& n) {
  GnssReceiverParams p;
  p.noise_horizontal_m = n.number("noise_horizontal_m", 0.0, 100.0);
  p.noise_vertical_m = n.number("noise_vertical_m", 0.0, 100.0);
  p.noise_velocity_m_s = n.number("noise_velocity_m_s", 0.0, 10.0);
  p.multipath_sigma_m = n.number("multipath_sigma_m", 0.0, 100.0);
  p.multipath_time_s = n.number("multipath_time_s", 0.01, 1e5);
  p.satellites_nominal = static_cast<int>(n.integer("satellites_nominal", 4, 64));
  p.satellites_min = static_cast<int>(n.integer("satellites_min", 4, p.satellites_nominal));
  p.satellite_change_rate_hz = n.number("satellite_change_rate_hz", 0.0, 10.0);
  p.hdop_nominal = n.number("hdop_nominal", 0.3, 50.0);
  p.vdop_ratio = n.number("vdop_ratio", 0.5, 10.0);
  p.uere_m = n.number("uere_m", 0.0, 100.0);
  p.outage_rate_hz = n.number("outage_rate_hz", 0.0, 1.0);
  p.outage_mean_duration_s = n.number("outage_mean_duration_s", 0.0, 3600.0);
  return p;
}

GnssReceiverModel::GnssReceiverModel(const GnssReceiverParams& p, std::uint64_t seed)
    : p_(p),
      rng_(seed),
      multipath_north_(p.multipath_sigma_m, p.multipath_time_s),
      multipath_east_(p.multipath_sigma_m, p.multipath_time_s),
      satellites_(p.satellites_nominal) {}

void GnssReceiverModel::update_outage(double dt_s) {
  if (outage_left_s_ > 0.0) {
    outage_left_s_ -= dt_s;
    return;
  }
  // Poisson arrivals: probability of at least one start within dt.
  if (p_.outage_rate_hz > 0.0 && uniform_(rng_) < -std::expm1(-p_.outage_rate_hz * dt_s)) {
    std::exponential_distribution<double> duration(1.0 / std::max(p_.outage_mean_duration_s, 1e-9));
    outage_left_s_ = duration(rng_);
  }
}

void GnssReceiverModel::update_satellites(double dt_s) {
  if (p_.satellite_change_rate_hz <= 0.0) return;
  if (uniform_(rng_) >= -std::expm1(-p_.satellite_change_rate_hz * dt_s)) return;
  // A step towards the nominal count is as likely as a step away from it, except at the bounds.
  const int step = uniform_(rng_) < 0.5 ? -1 : 1;
  satellites_ = std::clamp(satellites_ + step, p_.satellites_min, p_.satellites_nominal);
}

GnssMeasurement GnssReceiverModel::step(double dt_s, const Eigen::Vector3d& p_true_ned_m,
                                        const Eigen::Vector3d& v_true_ned_m_s,
                                        const Eigen::Vector3d& atmosphere_ned_m) {
  update_outage(dt_s);
  update_satellites(dt_s);
  multipath_north_.step(dt_s, normal_(rng_));
  multipath_east_.step(dt_s, normal_(rng_));
  const Eigen::Vector3d white(p_.noise_horizontal_m * normal_(rng_),
                              p_.noise_horizontal_m * normal_(rng_),
                              p_.noise_vertical_m * normal_(rng_));
  const Eigen::Vector3d white_v =
      p_.noise_velocity_m_s * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
  GnssMeasurement m;
  if (in_outage()) return m;
  m.has_fix = true;
  m.p_ned_m = p_true_ned_m + atmosphere_ned_m + offset_ned_m_ + white +
              Eigen::Vector3d(multipath_north_.value(), multipath_east_.value(), 0.0);
  m.v_ned_m_s = v_true_ned_m_s + white_v;
  m.satellites_used = satellites_;
  // DOP grows roughly with 1/sqrt(satellites) for a well spread constellation.
  m.hdop = p_.hdop_nominal * std::sqrt(static_cast<double>(p_.satellites_nominal) / satellites_);
  m.vdop = p_.vdop_ratio * m.hdop;
  m.pdop = std::hypot(m.hdop, m.vdop);
  m.horizontal_accuracy_m = m.hdop * p_.uere_m;
  m.vertical_accuracy_m = m.vdop * p_.uere_m;
  return m;
}

}  // namespace rig::sensors
