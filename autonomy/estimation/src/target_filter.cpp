#include "autonomy/estimation/target_filter.hpp"

#include <cmath>

namespace autonomy::estimation {

TargetObservation observation_from_relative(double stamp_s, int camera_id,
                                            const Eigen::Vector3d& p_rel_ground_m,
                                            const Eigen::Vector3d& p_world_body_m,
                                            const Eigen::Matrix3d& R_world_ground,
                                            double horizontal_distance_m,
                                            const TargetFilterParams& params) {
  TargetObservation o;
  o.stamp_s = stamp_s;
  o.camera_id = camera_id;
  const Eigen::Vector3d p = p_world_body_m + R_world_ground * p_rel_ground_m;
  o.p_world_m = p.head<2>();
  o.sigma_m = params.sigma_base_m + params.sigma_per_m * horizontal_distance_m;
  return o;
}

void TargetFilter::initialise(const TargetObservation& obs) {
  for (int i = 0; i < 2; ++i) {
    axes_[i].reset(obs.p_world_m[i], obs.sigma_m, params_.initial_velocity_sigma_m_s);
  }
  initialised_ = true;
  t_s_ = obs.stamp_s;
  last_update_s_ = obs.stamp_s;
  consecutive_rejections_ = 0;
  ++stats_.initialisations;
}

UpdateResult TargetFilter::update(const TargetObservation& obs) {
  if (!obs.p_world_m.allFinite() || !std::isfinite(obs.stamp_s) || !(obs.sigma_m > 0) ||
      !std::isfinite(obs.sigma_m)) {
    ++stats_.invalid;
    return UpdateResult::kRejectedInvalid;
  }
  if (!initialised_ || timed_out(obs.stamp_s)) {
    initialise(obs);
    return UpdateResult::kInitialised;
  }
  if (obs.stamp_s < t_s_ - params_.max_measurement_age_s) {
    ++stats_.stale;
    return UpdateResult::kRejectedStale;
  }
  const double q = params_.accel_psd_m2_s3;
  for (auto& a : axes_) a.predict(obs.stamp_s - t_s_, q);
  if (obs.stamp_s > t_s_) t_s_ = obs.stamp_s;
  // An observation from slightly before the filter time (the other camera's
  // frame finished later) is carried forward with the estimated velocity, and
  // its variance grows by what that velocity is uncertain.
  const double lag = t_s_ - obs.stamp_s;
  double z[2], r[2], d2 = 0;
  for (int i = 0; i < 2; ++i) {
    z[i] = obs.p_world_m[i] + lag * axes_[i].velocity_m_s();
    r[i] = obs.sigma_m * obs.sigma_m + lag * lag * axes_[i].velocity_variance();
    const double nu = axes_[i].innovation(z[i]);
    d2 += nu * nu / axes_[i].innovation_variance(r[i]);
  }
  if (d2 > params_.gate_chi2) {
    ++stats_.outliers;
    if (++consecutive_rejections_ >= params_.reinit_after_rejections) {
      initialise(obs);
      return UpdateResult::kInitialised;
    }
    return UpdateResult::kRejectedOutlier;
  }
  for (int i = 0; i < 2; ++i) axes_[i].update(z[i], r[i]);
  consecutive_rejections_ = 0;
  last_update_s_ = std::max(last_update_s_, obs.stamp_s);
  ++stats_.accepted;
  return UpdateResult::kAccepted;
}

TargetEstimate TargetFilter::estimate(double t_s) const {
  TargetEstimate e;
  e.stamp_s = t_s;
  if (!initialised_) return e;
  e.valid = !timed_out(t_s);
  for (int i = 0; i < 2; ++i) {
    double p, v, pp, vv;
    axes_[i].predicted(t_s - t_s_, params_.accel_psd_m2_s3, p, v, pp, vv);
    e.p_world_m[i] = p;
    e.v_world_m_s[i] = v;
    e.p_sigma_m[i] = std::sqrt(pp);
    e.v_sigma_m_s[i] = std::sqrt(vv);
  }
  return e;
}

TargetEstimate TargetFilter::step(double t_s) {
  if (initialised_ && t_s > t_s_) {
    for (auto& a : axes_) a.predict(t_s - t_s_, params_.accel_psd_m2_s3);
    t_s_ = t_s;
  }
  return estimate(t_s);
}

}  // namespace autonomy::estimation
