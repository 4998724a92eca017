#pragma once
// The period's attitude command from the mission's outputs and the MPC: the
// MPC's command while the mission navigates and the aircraft is in the air,
// else level attitude, no climb, no yaw (a hover request); without navigation
// the mission may ask for a climb rate (after touchdown: press down), and in
// the air it may replace the yaw rate (the search rotation).

#include <functional>

#include "autonomy/missions/mission_io.hpp"
#include "autonomy/planning/mpc.hpp"

namespace autonomy::app {

//! The MPC's step towards a target with a mode's limits (called only when it flies).
using MpcStep = std::function<planning::AttitudeCommand(const planning::NavigationTarget& target,
                                                        planning::OperationMode mode)>;

//! The command for one period; `status` is the flight controller's.
planning::AttitudeCommand compose_command(const missions::MissionOutputs& out,
                                          missions::FcStatus status, const MpcStep& mpc);

}  // namespace autonomy::app
