#pragma once
// Wind at the arena: a steady vector plus gusts from an Ornstein-Uhlenbeck
// process per axis, discretised exactly for the step (so its statistics do not
// depend on the step size), seeded by the caller. The field is uniform over the
// arena; drag on each body comes from the air velocity relative to the body.

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "rig/world/world_params.hpp"

namespace rig::world {

class WindModel {
 public:
  //! `seed` fixes the gust sequence.
  WindModel(const WindParams& params, std::uint64_t seed);

  //! Advances the gust process by `dt_s` and returns the new wind [m/s], world frame.
  const Eigen::Vector3d& step(double dt_s);
  //! The current wind [m/s], world frame (steady + gust, clipped).
  const Eigen::Vector3d& wind_world_m_s() const { return wind_world_m_s_; }
  //! The current gust alone [m/s], before clipping.
  const Eigen::Vector3d& gust_world_m_s() const { return gust_world_m_s_; }
  //! Replaces the steady component (a scenario event).
  void set_steady_world_m_s(const Eigen::Vector3d& steady);
  //! Fault hook: an extra gust [m/s, world frame] added to steady + gust (zero clears it).
  void set_fault_gust_world_m_s(const Eigen::Vector3d& gust);
  const Eigen::Vector3d& fault_gust_world_m_s() const { return fault_gust_world_m_s_; }

 private:
  void compose();

  WindParams params_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d gust_world_m_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_world_m_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d fault_gust_world_m_s_ = Eigen::Vector3d::Zero();
};

//! Quadratic drag per body axis: F_i = -1/2 rho CdA_i |u_i| u_i with u the body's
//! velocity relative to the air, in the body frame [N, body frame].
Eigen::Vector3d quadratic_drag_body_n(const Eigen::Vector3d& v_air_rel_body_m_s,
                                      const Eigen::Vector3d& drag_area_body_m2,
                                      double air_density_kg_m3);

}  // namespace rig::world
