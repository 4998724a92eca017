#pragma once
// The picking MAV's gripper as an actor of the ODE world (devices.md, the
// paper's Fig. 2): an outer tube hangs from the MAV body on a damped ball joint;
// the inner rod with the electromagnet at its end slides in it (a slider joint
// with stops at the shortest and the extended length, Coulomb friction), so
// gravity extends it and contact pushes it in; the rod switch closes when the
// rod is shortened. While on, the magnet pulls ferromagnetic bodies below its
// face with a force that falls with the gap, and once the face touches one a
// fixed joint holds it firmly; switching off, or a pull on the hold beyond the
// hold force, lets go. The 220 g hang from the MAV through the joints, so the
// rotors carry them like any payload.
//
// Example (a run, each control period):
//   Gripper gripper(world, mav.ode_body(), pivot_p_body_m, GripperParams::load(file), "mav1");
//   gripper.set_magnet(payload_node.magnet_on());        // the command as the node applies it
//   world.step_until(t);                                 // the actor acts every physics step
//   inputs.rod_switch_closed = gripper.rod_switch_closed();
// Parameters: models/devices/gripper.yaml, models/vehicles/picking_payload.yaml (pivot).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/world/world.hpp"

namespace rig::payload {

struct GripperParams {
  double length_extended_m = 0.31;     //!< rod length hanging free [m]
  double length_shortest_m = 0.19;     //!< rod length at its inner stop [m]
  double switch_shortening_m = 0.01;   //!< switch closes beyond this shortening [m]
  double rod_friction_n = 0.2;         //!< Coulomb friction of the slide [N]
  double tube_length_m = 0.14;         //!< outer tube collision cylinder length [m]
  double tube_radius_m = 0.012;        //!< outer tube collision cylinder radius [m]
  double ball_damping_n_m_s = 0.02;    //!< viscous damping of the ball joint [N m s/rad]
  double mass_total_kg = 0.22;         //!< whole gripper [kg]
  double mass_moving_kg = 0.09;        //!< rod and magnet [kg]
  double magnet_face_m = 0.05;         //!< side of the square face [m]
  double magnet_thickness_m = 0.025;   //!< height of the magnet body [m]
  double magnet_hold_force_n = 100.0;  //!< pull at zero gap and hold limit [N]
  double magnet_gap_scale_m = 0.002;   //!< F = F0 / (1 + gap / scale)^2 [m]
  double magnet_range_m = 0.03;        //!< no force beyond this gap [m]

  //! Reads models/devices/gripper.yaml (maps rod, ball_joint, mass, magnet).
  static GripperParams load(const firmware_bridge::params::ParameterNode& root);
  //! Pull of the magnet at `gap_m` [N] (nominal strength; 0 at and beyond the range).
  double pull_force_n(double gap_m) const;
};

class Gripper : public world::Actor {
 public:
  //! (The world owns the ODE bodies and joints: it frees them when destroyed.)
  //! Hangs the gripper from `mav_body` (already in `world`) with the ball joint at
  //! `pivot_p_body_m` [m, body frame], straight down in the world frame, the rod at
  //! `rod_length_m` (clamped to its stops; default extended, use a shorter one to
  //! start a MAV standing on the ground).
  Gripper(world::World& world, dBodyID mav_body, const Eigen::Vector3d& pivot_p_body_m,
          const GripperParams& params, const std::string& name,
          std::optional<double> rod_length_m = std::nullopt);
  Gripper(const Gripper&) = delete;
  Gripper& operator=(const Gripper&) = delete;

  void before_step(world::World& world, double t_s, double h_s) override;
  void after_step(world::World& world, double t_s) override;
  void append_truth(world::TruthFrame& frame) const override;

  //! Energises (true) or releases (false) the electromagnet.
  void set_magnet(bool on) { magnet_on_ = on; }
  bool magnet_on() const { return magnet_on_; }
  //! Fault hook (weak magnet): scales the pull and the hold force, 1 = nominal.
  void set_magnet_force_scale(double scale);
  double magnet_force_scale() const { return force_scale_; }

  //! Ball-joint centre to magnet face [m], after the last step.
  double rod_length_m() const { return rod_length_m_; }
  //! The rod switch (true: rod shortened beyond the switch travel).
  bool rod_switch_closed() const { return rod_switch_closed_; }
  //! Magnet pull applied in the last step [N] (0 when off, out of range or holding).
  double magnet_force_n() const { return magnet_force_n_; }
  //! The body the magnet holds firmly (a world body id), if any.
  std::optional<world::BodyId> held_body() const { return held_body_id_; }
  dBodyID held_ode_body() const { return held_; }
  //! Centre of the magnet's face [m, world frame] and the rod direction (unit,
  //! from the ball joint toward the face).
  Eigen::Vector3d magnet_face_world_m() const;
  Eigen::Vector3d rod_direction_world() const;
  //! Centre of the ball joint [m, world frame].
  Eigen::Vector3d pivot_world_m() const;
  //! Mass of all gripper bodies [kg].
  double mass_kg() const;

  dBodyID tube_body() const { return tube_; }
  dBodyID rod_body() const { return rod_; }
  world::GeomId magnet_geom() const { return magnet_geom_; }
  world::ActorId actor() const { return actor_; }
  const GripperParams& params() const { return params_; }

 private:
  void build_bodies(world::World& world, const Eigen::Vector3d& pivot_world_m,
                    const std::string& name);
  void build_joints(world::World& world, const Eigen::Vector3d& pivot_world_m);
  void damp_ball_joint();
  bool hold_overloaded() const;
  void try_hold(world::World& world);
  void release();
  void pull(const world::World& world);

  GripperParams params_;
  dBodyID mav_ = nullptr;
  dBodyID tube_ = nullptr;
  dBodyID rod_ = nullptr;
  dJointID ball_ = nullptr;
  dJointID ball_damper_ = nullptr;
  dJointID slider_ = nullptr;
  dJointID hold_ = nullptr;
  dJointFeedback hold_feedback_{};
  dBodyID held_ = nullptr;
  std::optional<world::BodyId> held_body_id_;
  world::GeomId magnet_geom_ = -1;
  world::ActorId actor_ = -1;
  double slider_zero_length_m_ = 0.0;  // rod length at slider position 0
  bool magnet_on_ = false;
  double force_scale_ = 1.0;
  double rod_length_m_ = 0.0;
  bool rod_switch_closed_ = false;
  double magnet_force_n_ = 0.0;
};

}  // namespace rig::payload
