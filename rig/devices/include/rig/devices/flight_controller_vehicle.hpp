#pragma once
// The vehicle behind the emulated N1 flight controller: what the flight
// controller knows about the aircraft (state in, SI units, explicit frames)
// and what it asks of it (commands out). The emulator core speaks the wire and
// runs the N1's logic (activation, authority, tasks, flight status, limits,
// broadcasts); everything physical sits behind this interface, so a
// kinematic stand-in (tests) and the ODE vehicle (rig/vehicle) both fit.
//
// Frames: "ground" is north-east-down (NED) at the take-off point; "body" is
// forward-right-down (FRD).

#include <Eigen/Geometry>
#include <cstdint>

namespace rig::devices {

//! Position of the RC mode switch.
enum class RcMode : std::uint8_t { p, a, f };

//! The RC as the flight controller reads it.
struct RcState {
  RcMode mode = RcMode::f;                            //!< P / A / F switch
  double roll = 0, pitch = 0, yaw = 0, throttle = 0;  //!< sticks, normalised to [-1, 1]
  bool gear_up = true;                                //!< landing-gear switch
};

//! What the flight controller knows about the aircraft.
struct FcVehicleState {
  Eigen::Quaterniond q_ground_body = Eigen::Quaterniond::Identity();  //!< attitude, NED -> FRD
  Eigen::Vector3d v_ground_m_s = Eigen::Vector3d::Zero();             //!< velocity, NED [m/s]
  Eigen::Vector3d a_ground_m_s2 = Eigen::Vector3d::Zero();            //!< acceleration, NED [m/s^2]
  Eigen::Vector3d w_body_rad_s = Eigen::Vector3d::Zero();             //!< angular rate, FRD [rad/s]
  double latitude_rad = 0;                                            //!< WGS84
  double longitude_rad = 0;                                           //!< WGS84
  double altitude_m = 0;                                              //!< fused altitude (MSL)
  double height_above_takeoff_m = 0;  //!< fused height above take-off
  std::uint8_t gps_health = 5;        //!< 0 (none) .. 5 (best)
  double battery_pct = 100;           //!< remaining [%]
  bool on_ground = true;              //!< landing gear in contact
  bool motors_on = false;             //!< motors spinning
  //! The take-off task reached its height by the attitude controller's own measure. The
  //! status follows the fused height; when that reads low (barometer ground effect) this
  //! still ends the task, as the N1's one estimate would.
  bool takeoff_task_done = false;
  RcState rc;  //!< the pilot's RC
  //! The N1's magnetometer: measured field, body FRD [G] (zero if not modelled).
  Eigen::Vector3d magnetometer_body_gauss = Eigen::Vector3d::Zero();
  //! The measured field's magnitude departs from the Earth's beyond the
  //! magnetometer's threshold in this sample (the compass looks inconsistent).
  bool magnetometer_disturbed = false;
};

//! Tasks the N1 runs on its own.
enum class FcTask : std::uint8_t { take_off, land, go_home };

//! A movement-control setpoint decoded, clamped and converted to SI.
struct FcSetpoint {
  enum class Horizontal : std::uint8_t { tilt, velocity, position_offset };
  enum class Vertical : std::uint8_t { velocity, height, thrust };
  enum class Yaw : std::uint8_t { angle, rate };
  enum class Frame : std::uint8_t { ground, body };

  Horizontal horizontal = Horizontal::velocity;  //!< what x/y are
  Frame frame = Frame::ground;  //!< ground: x north, y east; body: x forward, y right
  //! tilt: roll, pitch [rad]; velocity [m/s]; position offset [m]
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  Vertical vertical = Vertical::velocity;  //!< what z is
  double z = 0;              //!< climb rate up [m/s]; height above take-off [m]; thrust [0, 1]
  Yaw yaw_mode = Yaw::rate;  //!< what yaw is
  double yaw = 0;            //!< heading in ground frame [rad] or yaw rate [rad/s]
  bool stable = false;       //!< stable (position-holding) flag
};

//! The aircraft as the emulated flight controller sees it.
class FlightControllerVehicle {
 public:
  virtual ~FlightControllerVehicle() = default;
  //! Current state (called at every emulator step and broadcast).
  virtual FcVehicleState state() const = 0;
  //! Starts or stops the motors.
  virtual void set_motors(bool on) = 0;
  //! Starts an autonomous task (take off to a few metres, land, fly home and land).
  virtual void start_task(FcTask task) = 0;
  //! A new movement setpoint; replaces any running task.
  virtual void set_setpoint(const FcSetpoint& setpoint) = 0;
  //! Stop horizontal motion and hold height and heading (no command, lost authority).
  virtual void brake_and_hover() = 0;
};

}  // namespace rig::devices
