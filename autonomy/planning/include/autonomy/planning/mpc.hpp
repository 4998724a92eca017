#pragma once
// The trajectory generator as a model-predictive controller (paper Sec. 5.3,
// 5.4): every period the whole trajectory to the target is replanned from the
// measured state; the acceleration setpoint is sampled dt_setp ahead and
// turned into attitude, the vertical velocity into a climb rate, and yaw is
// proportional.
//
// Frames: world is the field frame (x, y on the ground, z up). The MPC plans
// in the world frame rotated about z by alpha = atan2(y_target - y,
// x_target - x), so the per-axis horizontal limit applies along the dominant
// motion. Commands are in the heading frame (x forward, y left, z up):
// pitch_rad > 0 accelerates forward by g tan(pitch), roll_rad > 0 accelerates
// to the left by g tan(roll), the paper's theta = atan2(a_x, g) and
// phi = atan2(a_y, g). The driver maps these to the flight controller's signs.

#include <array>
#include <filesystem>

#include "autonomy/planning/trajectory.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::planning {

//! Operation modes with their own limits (paper Table 4).
enum class OperationMode { kNormal = 0, kExploration = 1, kPicking = 2 };

//! Velocity limits of one operation mode.
struct ModeLimits {
  double v_max_xy_m_s = 8.33;  //!< horizontal velocity limit per MPC axis [m/s]
  double v_max_z_m_s = 1.0;    //!< vertical velocity limit [m/s]
};

//! Parameters of the MPC (models/autonomy/navigation.yaml).
struct MpcParameters {
  double period_s = 0.02;             //!< replanning period [s]
  double dt_setp_xy_s = 0.15;         //!< horizontal setpoint lookahead [s]
  double dt_setp_z_s = 0.5;           //!< vertical setpoint lookahead [s]
  double gravity_m_s2 = 9.81;         //!< gravity [m/s^2]
  double yaw_gain_1_s = 1.5;          //!< proportional yaw gain [1/s]
  double yaw_rate_max_rad_s = 1.75;   //!< yaw-rate clamp [rad/s]
  double alpha_min_distance_m = 0.3;  //!< keep alpha closer than this [m]
  double a_max_xy_m_s2 = 4.73;        //!< horizontal acceleration limit [m/s^2]
  double a_max_z_m_s2 = 10.0;         //!< vertical acceleration limit [m/s^2]
  double j_max_xy_m_s3 = 5.0;         //!< horizontal jerk limit [m/s^3]
  double j_max_z_m_s3 = 50.0;         //!< vertical jerk limit [m/s^3]
  std::array<ModeLimits, 3> modes{};  //!< indexed by OperationMode

  //! Reads the `mpc`, `limits` and `modes` sections; throws ParameterError.
  static MpcParameters load(const firmware_bridge::params::ParameterNode& root);
  //! Reads a navigation.yaml file.
  static MpcParameters load_file(const std::filesystem::path& path);
  //! Limits of the MPC axes (x', y', z) in a mode.
  Limits3 limits(OperationMode mode) const;
};

//! Measured MAV state (from the flight controller, 100 Hz).
struct MavState {
  std::array<double, 3> p_world_m{};     //!< position [m]
  std::array<double, 3> v_world_m_s{};   //!< velocity [m/s]
  std::array<double, 3> a_world_m_s2{};  //!< acceleration, gravity removed [m/s^2]
  double yaw_rad = 0.0;                  //!< heading, about world z from world x [rad]
};

//! Navigation target from the state machine (50 Hz).
struct NavigationTarget {
  std::array<double, 3> p_world_m{};    //!< target position now [m]
  std::array<double, 3> v_world_m_s{};  //!< target velocity; nonzero: intercept [m/s]
  double yaw_rad = 0.0;                 //!< desired heading [rad]
};

//! Command to the flight controller (50 Hz).
struct AttitudeCommand {
  double roll_rad = 0.0;          //!< > 0 accelerates to the left [rad]
  double pitch_rad = 0.0;         //!< > 0 accelerates forward [rad]
  double climb_rate_m_s = 0.0;    //!< vertical velocity, up positive [m/s]
  double yaw_rate_rad_s = 0.0;    //!< heading rate, counter-clockwise positive [rad/s]
  Status status;                  //!< planning outcome; on error the command is level hover
  bool intercepting = false;      //!< planned as an interception of a moving target
  double time_to_target_s = 0.0;  //!< duration of the current plan [s]
};

//! The MPC: a plain class, one call per control period.
class Mpc {
 public:
  //! With its parameters.
  explicit Mpc(const MpcParameters& params) : params_(params) {}

  //! Replans from `state` to `target` with the limits of `mode` and returns the command.
  AttitudeCommand step(const MavState& state, const NavigationTarget& target, OperationMode mode);

  //! The last plan, in the rotated MPC frame (origin at the world origin).
  const Trajectory& last_plan() const { return plan_; }
  //! Rotation alpha of the MPC frame about world z in the last step [rad].
  double alpha_rad() const { return alpha_rad_; }
  //! The parameters.
  const MpcParameters& params() const { return params_; }

 private:
  MpcParameters params_;
  Trajectory plan_;
  double alpha_rad_ = 0.0;
  bool have_alpha_ = false;
};

//! Wraps an angle to (-pi, pi] [rad].
double wrap_angle(double angle_rad);

}  // namespace autonomy::planning
