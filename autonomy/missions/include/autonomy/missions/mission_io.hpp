#pragma once
// What a mission state machine sees each control period and what it asks for.
// Plain data: the app fills the inputs from its drivers and estimators and
// carries out the outputs (flight-controller requests, MPC targets).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/planning/mpc.hpp"

namespace autonomy::missions {

//! The flight status the flight controller reports (DJI numbering).
enum class FcStatus {
  unknown = 0,
  standby = 1,
  taking_off = 2,
  in_air = 3,
  landing = 4,
  finishing_landing = 5
};

//! The landing pattern's estimate from the target filter, field frame.
struct TargetEstimate {
  std::array<double, 2> p_world_m{};    //!< pattern centre [m]
  std::array<double, 2> v_world_m_s{};  //!< its velocity [m/s]
  double pattern_height_m = 0.0;        //!< pattern height above the ground [m]
  double yaw_rad = 0.0;                 //!< pattern orientation (unused by the decision now) [rad]
  bool visible = false;                 //!< detected in a current frame
  double last_seen_s = 0.0;             //!< flight-controller time of the last detection [s]
};

struct MissionInputs {
  double t_s = 0.0;          //!< flight-controller time [s]
  planning::MavState mav{};  //!< position, velocity, acceleration, yaw (field frame)
  FcStatus fc_status = FcStatus::unknown;
  bool has_authority = false;  //!< this computer holds control authority
  int gps_health = 5;          //!< the N1's GPS health, 0 (no fix) .. 5 (best)
  double tilt_rad = 0.0;       //!< the body's tilt from upright (the N1's attitude) [rad]
  std::optional<TargetEstimate> target{};              //!< none until the pattern was first seen
  std::optional<std::array<bool, 8>> foot_switches{};  //!< none without the foot-switch bridge
};

//! A request to the flight controller that the app carries out before the period's movement
//! command.
enum class FcRequest { none, obtain_control, motors_on, take_off, land, motors_off };

struct MissionOutputs {
  FcRequest request = FcRequest::none;
  //! MPC target; none: hold attitude level, no climb (e.g. during a task or after landing).
  std::optional<planning::NavigationTarget> navigation{};
  planning::OperationMode mode = planning::OperationMode::kNormal;
  std::optional<double> yaw_rate_rad_s{};  //!< replaces the MPC's yaw control (search rotation)
  //! Without navigation: level attitude with this climb rate (after touchdown: press down).
  std::optional<double> climb_rate_m_s{};
  std::string state{};                //!< name of the state, for the downlink
  std::vector<std::string> events{};  //!< things that happened this period
  bool finished = false;              //!< the mission has ended
  std::string outcome{};              //!< when finished: landed, landed_at_home, aborted, ...
};

}  // namespace autonomy::missions
