#pragma once
// The MBZIRC 2017 treasure-hunt disks: thin ferromagnetic cylinders (0.5 kg,
// 20 cm; spec/mbzirc2017.md) as dynamic ODE bodies placed from a list in a
// models file, each with a name and a colour (data for perception and
// rendering). They lie on the ground, get pulled and held by a gripper's magnet
// and dangle under the MAV once picked. Not an actor: ODE moves them.
// Parameters: models/arenas/treasure_hunt_disks.yaml.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/world/world.hpp"

namespace rig::world {

//! What every disk is made of.
struct DiskBodyParams {
  double mass_kg = 0.5;                                    //!< mass [kg]
  double diameter_m = 0.2;                                 //!< diameter [m]
  double thickness_m = 0.02;                               //!< height of the cylinder [m]
  double friction_mu = 0.5;                                //!< Coulomb friction of its surface
  bool ferromagnetic = true;                               //!< attracts magnets
  Eigen::Vector3d drag_area_m2 = Eigen::Vector3d::Zero();  //!< CdA per body axis [m^2]
};

//! Reads a `disk` map (mass, diameter, thickness, friction, ferromagnetic, drag).
DiskBodyParams load_disk_body(const firmware_bridge::params::ParameterNode& node);

//! One disk of the list.
struct DiskPlacement {
  std::string name;                                     //!< unique, e.g. "red_1"
  std::string colour;                                   //!< colour class: red, green, blue, yellow
  Eigen::Vector3d rgb = Eigen::Vector3d::Ones();        //!< nominal colour, linear 0..1
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();  //!< centre of its bottom face [m]
  double yaw_rad = 0.0;                                 //!< rotation about the vertical [rad]
};

//! The disk file: the body and the list.
struct DiskFieldParams {
  DiskBodyParams body;
  std::vector<DiskPlacement> disks;
  //! Reads a disk file root (maps `disk`, list `placements`).
  static DiskFieldParams load(const firmware_bridge::params::ParameterNode& root);
  //! Loads `models/arenas/<name>.yaml` below `models_dir`.
  static DiskFieldParams load_named(const std::string& models_dir, const std::string& name);
};

class Disks {
 public:
  //! Adds one dynamic body per placement to `world`.
  Disks(World& world, const DiskFieldParams& params);

  std::size_t size() const { return bodies_.size(); }
  BodyId body(std::size_t i) const { return body_ids_.at(i); }
  dBodyID ode_body(std::size_t i) const { return bodies_.at(i); }
  GeomId geom(std::size_t i) const { return geoms_.at(i); }
  const DiskPlacement& placement(std::size_t i) const { return params_.disks.at(i); }
  const DiskBodyParams& body_params() const { return params_.body; }
  //! Index of the disk with this body (empty if it is not a disk).
  std::optional<std::size_t> index_of(dBodyID body) const;
  //! Centre of disk `i`'s top face [m, world frame].
  Eigen::Vector3d top_centre_world_m(std::size_t i) const;

 private:
  DiskFieldParams params_;
  std::vector<dBodyID> bodies_;
  std::vector<BodyId> body_ids_;
  std::vector<GeomId> geoms_;
};

}  // namespace rig::world
