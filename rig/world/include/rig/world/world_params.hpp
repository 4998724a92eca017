#pragma once
// Parameters of the ODE world and the wind, loaded from models/world/physics.yaml.

#include <Eigen/Core>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::world {

//! Wind: a steady vector plus a seeded Ornstein-Uhlenbeck gust on each axis.
struct WindParams {
  Eigen::Vector3d steady_world_m_s = Eigen::Vector3d::Zero();  //!< steady wind [m/s], world frame
  double gust_std_horizontal_m_s = 0.0;  //!< std. dev. of each horizontal gust component [m/s]
  double gust_std_vertical_m_s = 0.0;    //!< std. dev. of the vertical gust component [m/s]
  double gust_correlation_time_s = 1.0;  //!< correlation time of the gusts [s]
  double max_speed_m_s = 0.0;            //!< wind speed clip [m/s]

  //! Reads the `wind` map of a physics file.
  static WindParams load(const firmware_bridge::params::ParameterNode& node);
};

//! Integrator, contact and air parameters of one world.
struct WorldParams {
  double step_s = 0.0;                   //!< physics step [s]
  double gravity_m_s2 = 0.0;             //!< gravity along -z [m/s^2]
  int quickstep_iterations = 0;          //!< SOR iterations of dWorldQuickStep
  double contact_stiffness_n_m = 0.0;    //!< spring of one contact point [N/m]
  double contact_damping_n_s_m = 0.0;    //!< damper of one contact point [N*s/m]
  double contact_surface_layer_m = 0.0;  //!< allowed penetration [m]
  int max_contacts_per_pair = 0;         //!< contact points per geom pair
  double air_density_kg_m3 = 0.0;        //!< air density for drag [kg/m^3]
  double ground_friction_mu = 0.0;       //!< friction of the ground plane
  WindParams wind;                       //!< the wind field

  //! Reads a physics file root (maps `physics` and `wind`).
  static WorldParams load(const firmware_bridge::params::ParameterNode& root);
  //! Loads `models/world/physics.yaml` below `models_dir`.
  static WorldParams load_default(const std::string& models_dir);
};

}  // namespace rig::world
