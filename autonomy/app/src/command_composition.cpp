#include "autonomy/app/command_composition.hpp"

namespace autonomy::app {

planning::AttitudeCommand compose_command(const missions::MissionOutputs& out,
                                          missions::FcStatus status, const MpcStep& mpc) {
  const bool in_air = status == missions::FcStatus::in_air;
  planning::AttitudeCommand command;  // level, no climb, no yaw: a hover request
  if (out.navigation && in_air) command = mpc(*out.navigation, out.mode);
  if (!out.navigation && out.climb_rate_m_s) command.climb_rate_m_s = *out.climb_rate_m_s;
  if (out.yaw_rate_rad_s && in_air) command.yaw_rate_rad_s = *out.yaw_rate_rad_s;
  return command;
}

}  // namespace autonomy::app
