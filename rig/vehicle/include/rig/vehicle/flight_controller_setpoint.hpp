#pragma once
// The setpoint of the emulated N1 flight controller, in SI units. It mirrors
// what the DJI Onboard SDK's flight-control command can express, so the wire
// emulator (rig/devices) maps each DJI control flag byte and its four floats to
// one of these; the conversion of DJI's NED/FRD frames and degrees lives there.
//
// Frames: the world frame is the field frame, x and y on the ground, z up. The
// body frame is x forward, y left, z up. "Ground" horizontal values are in world
// x/y; "body" horizontal values are in the heading frame (x forward, y left,
// level), i.e. the world frame turned by the current yaw.
//
// Angles: yaw is about world +z, counter-clockwise from world x. Roll and pitch
// are the ZYX Euler angles of the body relative to the heading frame: positive
// pitch about +y (left) lowers the nose and accelerates forward (+x); positive
// roll about +x (forward) lowers the right side and accelerates to the right (-y).

#include <cstdint>

namespace rig::vehicle {

//! What the horizontal pair (x, y) means.
enum class HorizontalMode : std::uint8_t {
  kTiltAngle,       //!< x = roll [rad], y = pitch [rad] (frame ignored)
  kVelocity,        //!< x, y = horizontal velocity [m/s] in the chosen frame
  kPositionOffset,  //!< x, y = offset [m] from the current position in the chosen frame
};

//! What z means.
enum class VerticalMode : std::uint8_t {
  kClimbRate,  //!< z = climb rate [m/s], positive up
  kHeight,     //!< z = height above the home point [m]
  kThrust,     //!< z = total rotor thrust [N]
};

//! What yaw means.
enum class YawMode : std::uint8_t {
  kAngle,  //!< yaw = heading [rad] about world +z
  kRate,   //!< yaw = yaw rate [rad/s] about world +z
};

//! Frame of the horizontal values in velocity and position-offset modes.
enum class HorizontalFrame : std::uint8_t {
  kGround,  //!< world x, y
  kBody,    //!< heading frame: forward, left
};

//! One command of the autonomy to the flight controller.
struct FlightControllerSetpoint {
  HorizontalMode horizontal = HorizontalMode::kVelocity;  //!< meaning of x, y
  VerticalMode vertical = VerticalMode::kClimbRate;       //!< meaning of z
  YawMode yaw_mode = YawMode::kRate;                      //!< meaning of yaw
  HorizontalFrame frame = HorizontalFrame::kGround;       //!< frame of x, y
  double x = 0.0;    //!< roll [rad], velocity x [m/s] or offset x [m]
  double y = 0.0;    //!< pitch [rad], velocity y [m/s] or offset y [m]
  double z = 0.0;    //!< climb rate [m/s], height [m] or thrust [N]
  double yaw = 0.0;  //!< heading [rad] or yaw rate [rad/s]
};

//! The flight status the N1 reports (DJI's numbering in its broadcast).
enum class FlightStatus : std::uint8_t {
  kStandby = 1,           //!< on the ground, motors off or idling
  kTakingOff = 2,         //!< automatic take-off running
  kInAir = 3,             //!< flying (following setpoints, a task, or hovering)
  kLanding = 4,           //!< automatic landing descending
  kFinishingLanding = 5,  //!< touched down, spinning down
};

//! The automatic task running, if any.
enum class FlightTask : std::uint8_t {
  kNone,     //!< setpoints or failsafe hover
  kTakeOff,  //!< climbing to the take-off height
  kLand,     //!< descending to touchdown
  kGoHome,   //!< climbing, flying back to home, then landing
};

//! Answer to a command.
enum class CommandResult : std::uint8_t {
  kAccepted,  //!< carried out
  kRejected,  //!< not allowed in the current status (e.g. land while standing)
};

}  // namespace rig::vehicle
