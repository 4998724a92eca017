#include "rig/world/wind.hpp"

#include <cmath>

namespace rig::world {

WindModel::WindModel(const WindParams& params, std::uint64_t seed) : params_(params), rng_(seed) {
  // Start the gust in its stationary distribution so a run has no warm-up transient.
  gust_world_m_s_ = Eigen::Vector3d(params_.gust_std_horizontal_m_s * normal_(rng_),
                                    params_.gust_std_horizontal_m_s * normal_(rng_),
                                    params_.gust_std_vertical_m_s * normal_(rng_));
  compose();
}

const Eigen::Vector3d& WindModel::step(double dt_s) {
  // Exact discretisation of dx = -x/T dt + sigma sqrt(2/T) dW.
  const double a = std::exp(-dt_s / params_.gust_correlation_time_s);
  const double b = std::sqrt(1.0 - a * a);
  const Eigen::Vector3d sigma(params_.gust_std_horizontal_m_s, params_.gust_std_horizontal_m_s,
                              params_.gust_std_vertical_m_s);
  for (int i = 0; i < 3; ++i) {
    gust_world_m_s_[i] = a * gust_world_m_s_[i] + b * sigma[i] * normal_(rng_);
  }
  compose();
  return wind_world_m_s_;
}

void WindModel::set_steady_world_m_s(const Eigen::Vector3d& steady) {
  params_.steady_world_m_s = steady;
  compose();
}

void WindModel::set_fault_gust_world_m_s(const Eigen::Vector3d& gust) {
  fault_gust_world_m_s_ = gust;
  compose();
}

void WindModel::compose() {
  wind_world_m_s_ = params_.steady_world_m_s + gust_world_m_s_ + fault_gust_world_m_s_;
  const double speed = wind_world_m_s_.norm();
  if (speed > params_.max_speed_m_s) {
    wind_world_m_s_ *= params_.max_speed_m_s / speed;
  }
}

Eigen::Vector3d quadratic_drag_body_n(const Eigen::Vector3d& v_air_rel_body_m_s,
                                      const Eigen::Vector3d& drag_area_body_m2,
                                      double air_density_kg_m3) {
  return -0.5 * air_density_kg_m3 *
         drag_area_body_m2.cwiseProduct(v_air_rel_body_m_s.cwiseAbs())
             .cwiseProduct(v_air_rel_body_m_s);
}

}  // namespace rig::world
