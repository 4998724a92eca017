#pragma once
// The inputs of one control step, assembled from the drivers' and estimators'
// latest values: the base station's GNSS correction applied to the position,
// the foot switches as one flag per switch, and the mission's inputs.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "autonomy/app/fc_state.hpp"
#include "autonomy/app/gnss_correction.hpp"
#include "autonomy/missions/mission_io.hpp"

namespace autonomy::app {

//! The correction's step at flight-controller time `t_s`, then its offset subtracted from
//! `mav`'s horizontal position. Returns the line to log when the correction started or
//! stopped.
std::optional<std::string> correct_position(GnssCorrection& correction, double t_s,
                                            planning::MavState& mav);

//! Switch bits (bit i = switch i closed) as one flag per switch.
std::array<bool, 8> switches_closed(std::uint8_t bits);

//! The mission's inputs: the (corrected) state `s`, whether this computer holds control
//! authority, the target estimate (none before the first detection or without cameras)
//! and the foot switches' bits (none without the bridge or before its first report).
missions::MissionInputs mission_inputs(const FcState& s, bool has_authority,
                                       const std::optional<missions::TargetEstimate>& target,
                                       std::optional<std::uint8_t> foot_switch_bits);

}  // namespace autonomy::app
