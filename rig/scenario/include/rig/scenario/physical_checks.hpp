#pragma once
// Checks of a loaded scenario against the models it names, for what a file's
// own ranges cannot say: where the MAVs start relative to the arena, to each
// other and to the landing vehicle. A start the world cannot hold (outside the
// field, inside another body) is a configuration error with file, line and
// key, before ODE sees it: a MAV at 1e308 m or two overlapping bodies end in a
// solver assertion, not a run.

#include <filesystem>

#include "rig/scenario/scenario.hpp"

namespace rig::scenario {

//! Highest start above the ground accepted [m] (the usual legal ceiling for small UAVs).
inline constexpr double kMaxStartHeightM = 120.0;

//! Throws ParameterError at the offending vehicle's key when a MAV starts outside
//! the arena, within another MAV's footprint, or on the landing vehicle's track
//! below the platform top. Loads models/arenas/<arena>.yaml and
//! models/vehicles/<model>.yaml below `models_dir`.
void check_against_models(const Scenario& scenario, const std::filesystem::path& models_dir);

}  // namespace rig::scenario
