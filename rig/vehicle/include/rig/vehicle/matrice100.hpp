#pragma once
// The DJI Matrice 100 as an actor of the ODE world: one rigid body with the
// mass and inertia of the file (a payload changes them), four rotors with
// thrust k*w^2, reaction torque, motor lag and saturation, quadratic body drag
// in the wind, a battery, and four landing feet. Each foot is a contact box
// with two micro switches (eight in all) and a magnet that pulls toward a
// ferromagnetic surface within a few millimetres. The emulated N1 inner loop
// (FlightController) runs at its own rate inside the physics step.
//
// Example:
//   rig::world::World world(rig::world::WorldParams::load_default(models), seed);
//   Matrice100 mav(world, Matrice100Params::load_default(models), "mav1", {0, 0, 0.3}, 0.0);
//   mav.flight_controller().take_off();
//   world.step_until(10.0);

#include <array>
#include <functional>
#include <string>

#include "rig/vehicle/battery.hpp"
#include "rig/vehicle/flight_controller.hpp"
#include "rig/vehicle/matrice100_params.hpp"
#include "rig/vehicle/rotor_mixer.hpp"
#include "rig/world/world.hpp"

namespace rig::vehicle {

class Matrice100 : public world::Actor {
 public:
  //! Number of foot switches (two per foot).
  static constexpr int kSwitches = 8;

  //! Adds the MAV to `world` with its body origin (centre of mass) at `p_world_m`.
  Matrice100(world::World& world, const Matrice100Params& params, const std::string& name,
             const Eigen::Vector3d& p_world_m, double yaw_rad);

  void before_step(world::World& world, double t_s, double h_s) override;
  void after_step(world::World& world, double t_s) override;
  void append_truth(world::TruthFrame& frame) const override;

  //! The emulated N1: tasks, setpoints, status.
  FlightController& flight_controller() { return fc_; }
  const FlightController& flight_controller() const { return fc_; }
  //! Switches the foot magnets on or off.
  void set_magnets(bool on) { magnets_on_ = on; }
  //! Fault hook (weak magnet): scales the pull of every foot magnet, 1 = nominal.
  void set_magnet_force_scale(double scale);
  double magnet_force_scale() const { return magnet_force_scale_; }
  //! Fault hook (motor failure): scales rotor `i`'s thrust and reaction torque,
  //! 0 = a dead motor or ESC, 1 = nominal. The inner loop does not know.
  void set_rotor_thrust_scale(int i, double scale);
  double rotor_thrust_scale(int i) const {
    return rotor_thrust_scale_.at(static_cast<std::size_t>(i));
  }
  bool magnets_on() const { return magnets_on_; }
  //! Foot switch states, foot-major (foot i has switches 2i and 2i+1).
  const std::array<bool, kSwitches>& foot_switches() const { return switches_; }
  //! Adds a payload point mass at `p_body_m` (0 removes it). The centre of mass
  //! stays at the body origin (ODE's convention); the inertia gains m r^2 terms.
  void set_payload(double mass_kg, const Eigen::Vector3d& p_body_m);
  //! Total mass [kg].
  double mass_kg() const { return mass_kg_; }

  //! Height of the centre of mass above a flat surface the feet stand on [m].
  static double standing_height_m(const Matrice100Params& params);

  //! True state of the body.
  VehicleState state() const;
  //! What the N1's loops fly on: its own estimate of the state, computed from
  //! the truth by the aircraft's sensor models. Empty: the loops fly on the truth
  //! (ideal sensors). The callable must stay valid while it is set.
  using StateEstimate = std::function<VehicleState(const VehicleState& truth)>;
  void set_state_estimate(StateEstimate estimate) { state_estimate_ = std::move(estimate); }
  //! Acceleration of the centre of mass over the last step [m/s^2, world frame]
  //! (the IMU's specific force is this minus gravity).
  const Eigen::Vector3d& acceleration_world_m_s2() const { return accel_world_m_s2_; }
  //! Rotor speeds [rad/s].
  const std::array<double, 4>& rotor_omega_rad_s() const { return motors_.omega_rad_s(); }
  //! Thrust of rotor `i` [N].
  double rotor_thrust_n(int i) const;
  //! Magnet force of foot `i` last step [N].
  double magnet_force_n(int i) const { return magnet_force_n_.at(static_cast<std::size_t>(i)); }
  const Battery& battery() const { return battery_; }
  Battery& battery() { return battery_; }

  world::BodyId body() const { return body_id_; }
  dBodyID ode_body() const { return body_; }
  world::ActorId actor() const { return actor_; }
  //! Geom of foot `i`.
  world::GeomId foot_geom(int i) const { return feet_.at(static_cast<std::size_t>(i)); }
  const Matrice100Params& params() const { return params_; }

 private:
  void set_mass();
  void apply_rotor_forces();
  void apply_magnets(const world::World& world);
  void update_switches(const world::World& world);

  Matrice100Params params_;
  RotorMixer mixer_;
  MotorBank motors_;
  Battery battery_;
  FlightController fc_;
  StateEstimate state_estimate_;
  dBodyID body_ = nullptr;
  world::BodyId body_id_ = -1;
  world::ActorId actor_ = -1;
  std::array<world::GeomId, 4> feet_{};
  std::array<dGeomID, 4> foot_geoms_{};
  world::GeomId frame_geom_ = -1;
  std::array<bool, kSwitches> switches_{};
  std::array<double, 4> magnet_force_n_{};
  std::array<double, 4> omega_cmd_{};
  bool magnets_on_ = false;
  double magnet_force_scale_ = 1.0;
  std::array<double, 4> rotor_thrust_scale_{1.0, 1.0, 1.0, 1.0};
  double mass_kg_ = 0.0;
  double payload_kg_ = 0.0;
  Eigen::Vector3d payload_p_body_m_ = Eigen::Vector3d::Zero();
  int control_divider_ = 1;
  std::int64_t step_count_ = 0;
  double last_t_s_ = 0.0;
  Eigen::Vector3d last_v_world_m_s_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_world_m_s2_ = Eigen::Vector3d::Zero();
};

}  // namespace rig::vehicle
