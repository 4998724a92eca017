#pragma once
// One ODE world: ground plane, arena geoms with materials, registered bodies
// with drag, the wind, contacts and the truth stream. Stepping is single-threaded
// and restores the world's own state of ODE's global random generator around
// each step, so several worlds in one process stay reproducible as long as they
// are stepped one at a time (never concurrently).
//
// A step is split in stages (as MuJoCo's mj_step1/mj_step2):
//   1. actors' before_step (controls, kinematic poses, magnets, faults)
//   2. wind update and drag on every registered body
//   3. collision detection -> contact joints (and the contact list); bodies joined
//      by a joint (gripper links, a held disk) do not collide with each other
//   4. dWorldQuickStep
//   5. actors' after_step (switches, sensors), then the truth frame

#include <ode/ode.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rig/world/truth.hpp"
#include "rig/world/wind.hpp"
#include "rig/world/world_params.hpp"

namespace rig::world {

//! Surface properties of a geom.
struct Material {
  std::string name;            //!< for reports
  double friction_mu = 0.5;    //!< Coulomb friction coefficient (pairs use the geometric mean)
  bool ferromagnetic = false;  //!< attracts magnets
};
using MaterialId = std::int32_t;

//! One contact point of the last collision pass.
struct ContactPoint {
  GeomId geom_a = -1;                                   //!< first geom (as ODE reported it)
  GeomId geom_b = -1;                                   //!< second geom
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();  //!< contact position [m]
  Eigen::Vector3d n_world = Eigen::Vector3d::UnitZ();   //!< normal, pointing into geom_a
  double depth_m = 0.0;                                 //!< penetration [m]
};

//! Result of a ray cast.
struct RayHit {
  GeomId geom = -1;                                     //!< geom hit
  double distance_m = 0.0;                              //!< from the ray origin [m]
  dBodyID body = nullptr;                               //!< its body (nullptr for static geoms)
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();  //!< hit point [m]
  //! Surface normal at the hit, unit, turned to face the ray (n . dir <= 0).
  Eigen::Vector3d n_world = Eigen::Vector3d::UnitZ();
};

class World;

//! Something that takes part in each step (MAV, landing vehicle, object mover).
class Actor {
 public:
  virtual ~Actor() = default;
  //! Stage 1: apply forces, set kinematic poses; `t_s` is the time at the step's start.
  virtual void before_step(World& world, double t_s, double h_s) = 0;
  //! Stage 5: read contacts and state after the step; `t_s` is the time at its end.
  virtual void after_step(World& world, double t_s) = 0;
  //! Adds the actor's switches and signals to the truth frame.
  virtual void append_truth(TruthFrame& frame) const = 0;
};

class World {
 public:
  //! Creates the world with a ground plane at z = 0; `seed` fixes every random source.
  World(const WorldParams& params, std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  //! Advances one physics step.
  void step();
  //! Steps until the simulated time reaches `t_s` (rounded to whole steps).
  void step_until(double t_s);

  //! Simulated time [s] (step count times the step).
  double time_s() const { return static_cast<double>(steps_) * params_.step_s; }
  //! Steps done.
  std::int64_t steps() const { return steps_; }
  const WorldParams& params() const { return params_; }
  dWorldID ode_world() const { return world_; }
  dSpaceID ode_space() const { return space_; }
  //! A seed for a named sub-model (derived from the world seed; stable across runs).
  std::uint64_t derive_seed(std::uint64_t salt) const;
  //! The seed of the random source called `name` (e.g. "mav1/feet/switches"): the
  //! scenario's seed mixed with a hash of the name (FNV-1a, the same on every
  //! machine), so every source has its own and none is another's plus one.
  std::uint64_t derive_seed(std::string_view name) const;

  //! Adds a material; its index is its id.
  MaterialId add_material(const Material& material);
  const Material& material(MaterialId id) const { return materials_.at(static_cast<size_t>(id)); }
  //! Registers a geom created in ode_space(): name, material, owner (-1 for the arena).
  GeomId add_geom(dGeomID geom, const std::string& name, MaterialId material, ActorId owner);
  const std::string& geom_name(GeomId id) const { return geoms_.at(static_cast<size_t>(id)).name; }
  ActorId geom_owner(GeomId id) const { return geoms_.at(static_cast<size_t>(id)).owner; }
  //! The body a geom is attached to (nullptr for static geoms).
  dBodyID geom_body(GeomId id) const {
    return dGeomGetBody(geoms_.at(static_cast<size_t>(id)).geom);
  }
  //! The ground plane's geom and material.
  GeomId ground_geom() const { return ground_geom_; }
  MaterialId ground_material() const { return ground_material_; }
  //! Sets a geom's material (e.g. a slippery platform in a test).
  void set_geom_material(GeomId id, MaterialId material);
  MaterialId geom_material(GeomId id) const { return geoms_.at(static_cast<size_t>(id)).material; }

  //! Creates a body and puts it in the truth stream; `drag_area_body_m2` (CdA per body
  //! axis) enables wind drag on it.
  BodyId add_body(dBodyID body, const std::string& name,
                  const Eigen::Vector3d& drag_area_body_m2 = Eigen::Vector3d::Zero());
  dBodyID body(BodyId id) const { return bodies_.at(static_cast<size_t>(id)).body; }
  const std::string& body_name(BodyId id) const { return bodies_.at(static_cast<size_t>(id)).name; }
  //! The id of a registered body (empty for a body the world does not know).
  std::optional<BodyId> body_id(dBodyID body) const;
  //! Changes a body's drag areas [m^2, body frame].
  void set_body_drag(BodyId id, const Eigen::Vector3d& drag_area_body_m2);

  //! Registers an actor (not owned; it must outlive the world's last step); actors run
  //! in registration order.
  ActorId add_actor(Actor* actor);

  //! The wind model (steady + gusts).
  WindModel& wind() { return wind_; }
  const Eigen::Vector3d& wind_world_m_s() const { return wind_.wind_world_m_s(); }

  //! Contact points of the last step's collision pass.
  const std::vector<ContactPoint>& contacts() const { return contacts_; }
  //! Nearest registered geom along a ray from `origin_world_m` (unit `dir_world`, both
  //! world frame) within `length_m`, skipping every geom attached to one of
  //! `ignore_bodies` (a MAV's range finder must not see the MAV). ODE's ray geom
  //! against the space (dSpaceCollide2), so any geom class ODE collides with a ray
  //! counts. Empty when nothing lies within `length_m`.
  std::optional<RayHit> cast_ray(const Eigen::Vector3d& origin_world_m,
                                 const Eigen::Vector3d& dir_world, double length_m,
                                 std::span<const dBodyID> ignore_bodies = {}) const;
  //! Nearest ferromagnetic geom along a ray from `origin_world_m` (unit `dir_world`).
  std::optional<RayHit> cast_ray_to_ferromagnetic(const Eigen::Vector3d& origin_world_m,
                                                  const Eigen::Vector3d& dir_world,
                                                  double length_m) const;

  //! Called after each step with the new truth frame (nullptr: none).
  void set_truth_callback(std::function<void(const TruthFrame&)> callback);
  //! The last truth frame.
  const TruthFrame& truth() const { return truth_; }

  //! Counters of bad state (NaN bodies reset, etc.).
  std::int64_t nan_resets() const { return nan_resets_; }

 private:
  struct GeomInfo {
    dGeomID geom;
    std::string name;
    MaterialId material;
    ActorId owner;
  };
  struct BodyInfo {
    dBodyID body;
    std::string name;
    Eigen::Vector3d drag_area_body_m2;
  };

  static void near_callback(void* data, dGeomID a, dGeomID b);
  static void ray_callback(void* data, dGeomID ray, dGeomID geom);
  void aim_ray(const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& dir_world,
               double length_m) const;
  void collide_pair(dGeomID a, dGeomID b);
  void apply_drag();
  void guard_finite();
  void fill_truth();

  WorldParams params_;
  std::uint64_t seed_;
  unsigned long ode_rand_state_;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contact_group_ = nullptr;
  dGeomID ray_ = nullptr;
  WindModel wind_;
  double contact_erp_ = 0.0;
  double contact_cfm_ = 0.0;
  std::vector<Material> materials_;
  std::vector<GeomInfo> geoms_;
  std::vector<GeomId> ferromagnetic_geoms_;
  std::vector<BodyInfo> bodies_;
  std::vector<Actor*> actors_;
  std::vector<ContactPoint> contacts_;
  std::vector<dContact> scratch_;
  std::vector<ContactTruth> previous_pairs_;
  GeomId ground_geom_ = -1;
  MaterialId ground_material_ = -1;
  std::int64_t steps_ = 0;
  std::int64_t nan_resets_ = 0;
  TruthFrame truth_;
  std::function<void(const TruthFrame&)> truth_callback_;
};

//! Initialises ODE once per process and its per-thread data for the calling thread.
void ensure_ode_initialised();

}  // namespace rig::world
