#pragma once
// The emulated N1 flight controller: the physics side of the DJI autopilot as
// the Onboard SDK sees it. It takes SI setpoints (flight_controller_setpoint.hpp)
// and tasks (motors on/off, take-off, land, go-home) and turns the state it
// estimates (its own fused estimate, or the truth with ideal sensors) into rotor speed commands.
//
// Shape of the loop (every 1/control_rate_hz):
//   setpoint -> tilt command (tilt mode directly; velocity and position modes
//   through a velocity loop, a = k_v (v* - v), tilt = atan(a / g)), clipped to
//   the tilt limit -> first-order reference (tau, gain from the identified
//   response) -> attitude tracking on SO(3) -> body rate loop -> torques;
//   climb rate (or height) loop with a banded integrator -> total thrust;
//   yaw rate (or angle) -> first-order yaw-rate reference, clipped.
// The result is an attitude response like the real N1's first-order one, not a
// perfect one, with its limits on tilt, climb and yaw rate.
//
// Status follows DJI's flight status: standby on the ground, taking off, in
// air, landing, finishing landing. In the air without a fresh setpoint (older
// than setpoint_timeout_s) the N1 holds position and height (failsafe hover).
// Setpoints are ignored while a task runs; motors_off is obeyed at any time
// (the landing MAV switches its rotors off on touchdown).
//
// Example:
//   FlightController fc(params.flight_controller, params.airframe, mixer, 9.81);
//   fc.take_off();                        // CommandResult::kAccepted
//   omega = fc.update(state, t);          // every control period
//   fc.set_setpoint({HorizontalMode::kTiltAngle, VerticalMode::kClimbRate,
//                    YawMode::kRate, HorizontalFrame::kGround, 0.0, 0.2, 0.0, 0.0}, t);

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>

#include "rig/vehicle/flight_controller_setpoint.hpp"
#include "rig/vehicle/matrice100_params.hpp"
#include "rig/vehicle/rotor_mixer.hpp"

namespace rig::vehicle {

//! The state the N1 controls on: its own fused estimate (Matrice100::set_state_estimate;
//! the sensor error models belong to rig/sensors), or the truth with ideal sensors.
struct VehicleState {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();               //!< position [m]
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();             //!< velocity [m/s]
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();  //!< attitude
  Eigen::Vector3d w_body_rad_s = Eigen::Vector3d::Zero();            //!< body rates [rad/s]
};

//! Counters for the run report.
struct FlightControllerCounters {
  std::int64_t setpoints = 0;          //!< setpoints received
  std::int64_t setpoints_ignored = 0;  //!< received during a task or with motors off
  std::int64_t failsafe_entries = 0;   //!< times the hover failsafe engaged
  std::int64_t rejected_commands = 0;  //!< task or motor commands refused
};

class FlightController {
 public:
  FlightController(const FlightControllerParams& params, const AirframeParams& airframe,
                   const RotorMixer& mixer, double gravity_m_s2);

  //! Starts the motors at idle (standby only); the home point is set on the next update.
  CommandResult motors_on();
  //! Stops the motors at once, in any status.
  CommandResult motors_off();
  //! Automatic take-off to takeoff_height_m above the current position (standby only).
  CommandResult take_off();
  //! Automatic landing at the current position (in air only).
  CommandResult land();
  //! Climb to go_home_height_m, fly to the home point, land (in air only).
  CommandResult go_home();
  //! A setpoint received at simulated time `stamp_s` [s]; it holds until replaced or stale.
  void set_setpoint(const FlightControllerSetpoint& setpoint, double stamp_s);

  //! One control period: state at time `t_s` -> rotor speed commands [rad/s].
  std::array<double, 4> update(const VehicleState& state, double t_s);

  FlightStatus status() const { return status_; }     //!< DJI flight status
  FlightTask task() const { return task_; }           //!< running task
  bool motors_are_on() const { return motors_on_; }   //!< motors spinning
  bool failsafe_active() const { return failsafe_; }  //!< hovering for lack of setpoints
  const Eigen::Vector3d& home_world_m() const { return home_world_m_; }  //!< home point [m]
  //! Reference attitude (roll, pitch, yaw) the tracking loop follows [rad].
  Eigen::Vector3d attitude_reference_rad() const { return {roll_ref_, pitch_ref_, yaw_ref_}; }
  //! Total thrust last commanded [N].
  double thrust_command_n() const { return thrust_cmd_n_; }
  const FlightControllerCounters& counters() const { return counters_; }

 private:
  // A setpoint resolved against the state when it took effect: world frame,
  // absolute position targets.
  struct Command {
    HorizontalMode horizontal = HorizontalMode::kVelocity;
    Eigen::Vector2d xy = Eigen::Vector2d::Zero();  // tilt (roll, pitch), velocity or position
    double speed_limit_m_s = 0.0;
    VerticalMode vertical = VerticalMode::kClimbRate;
    double z = 0.0;  // climb rate, height above home or thrust
    double climb_limit_m_s = 0.0;
    double descent_limit_m_s = 0.0;
    YawMode yaw_mode = YawMode::kRate;
    double yaw = 0.0;
  };
  enum class GoHomePhase : std::uint8_t { kClimb, kCruise };

  Command resolve(const FlightControllerSetpoint& sp, const VehicleState& s) const;
  Command hold_here(const VehicleState& s) const;
  void process_requests(const VehicleState& s);
  bool ground_detected(const Command& c, const VehicleState& s, double t_s);
  Command choose_command(const VehicleState& s, double t_s);
  std::array<double, 4> control(const Command& c, const VehicleState& s, double dt);
  std::array<double, 4> idle() const;
  void begin_landing(const VehicleState& s);
  void reset_loops(const VehicleState& s);
  double yaw_angle_rate(double error_rad) const;
  double height_m(const VehicleState& s) const { return s.p_world_m.z() - home_world_m_.z(); }

  FlightControllerParams p_;
  AirframeParams airframe_;
  RotorMixer mixer_;
  double g_;
  double dt_nominal_;

  FlightStatus status_ = FlightStatus::kStandby;
  FlightTask task_ = FlightTask::kNone;
  GoHomePhase go_home_phase_ = GoHomePhase::kClimb;
  bool motors_on_ = false;
  bool failsafe_ = false;
  bool hovering_ = false;
  bool set_home_pending_ = false;
  bool takeoff_pending_ = false;
  bool go_home_pending_ = false;
  bool land_pending_ = false;

  FlightControllerSetpoint setpoint_;
  double setpoint_stamp_s_ = -1.0e300;
  bool setpoint_pending_ = false;
  bool have_setpoint_ = false;
  Command setpoint_cmd_;
  Command hold_cmd_;

  Eigen::Vector3d home_world_m_ = Eigen::Vector3d::Zero();
  double go_home_height_m_ = 0.0;
  double touchdown_since_s_ = -1.0;
  double ground_since_s_ = -1.0;  // SDK descent commanded without descending since
  double finishing_since_s_ = 0.0;
  double last_t_s_ = -1.0;

  double roll_ref_ = 0.0;
  double pitch_ref_ = 0.0;
  double yaw_ref_ = 0.0;
  double yaw_rate_ref_ = 0.0;
  double climb_integral_ = 0.0;
  Eigen::Vector2d velocity_integral_ = Eigen::Vector2d::Zero();
  double thrust_cmd_n_ = 0.0;
  FlightControllerCounters counters_;
};

}  // namespace rig::vehicle
