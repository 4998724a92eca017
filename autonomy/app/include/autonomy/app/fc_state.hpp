#pragma once
// What the autonomy knows of its own aircraft, from the flight controller's
// broadcast, in the field frame the mission and the MPC work in.

#include <cstdint>

#include "autonomy/drivers/dji_driver.hpp"
#include "autonomy/missions/mission_io.hpp"
#include "autonomy/planning/mpc.hpp"
#include "firmware_bridge/field_frame/field_frame.hpp"

namespace autonomy::app {

struct FcState {
  double t_s = 0;                     //!< flight-controller time [s]
  std::uint32_t ticks = 0;            //!< the same in 1/400 s ticks
  planning::MavState mav{};           //!< field frame
  double height_above_takeoff_m = 0;  //!< the broadcast's fused height [m]
  missions::FcStatus status = missions::FcStatus::unknown;
  double roll_rad = 0, pitch_rad = 0;  //!< FLU roll and pitch, for limits and the downlink [rad]
  int gps_health = 0;                  //!< the broadcast's GPS health, 0 (none) .. 5 (best)
};

//! Converts a broadcast. Position: GNSS latitude/longitude mapped into the
//! field frame horizontally, and the fused height above take-off vertically
//! (the barometric height, as the N1 reports it; the MAV starts on the ground).
FcState fc_state_from_broadcast(const drivers::DjiBroadcast& b,
                                const firmware_bridge::field_frame::FieldFrame& field,
                                double takeoff_ground_z_m = 0.0);

//! The MPC's heading-frame command as DJI movement control (roll/pitch angle in
//! degrees in FRD, climb rate up, yaw rate in deg/s clockwise).
firmware_bridge::dji::MovementControl movement_from_attitude(const planning::AttitudeCommand& c);

}  // namespace autonomy::app
