#pragma once
// Entry points of the profile solvers (internal); states must be inside the limits.

#include "autonomy/planning/axis.hpp"
#include "profile_math.hpp"

namespace autonomy::planning::detail {

//! Time-optimal seven-phase profile from s0 to sf; false if none was found.
bool solve_time_optimal_main(const AxisState& s0, const AxisState& sf, const AxisLimits& lim,
                             MainProfile& out);

//! Seven-phase profile of exactly `duration` whose cruise velocity is lowered
//! (the paper's synchronisation); false if no such profile exists.
bool solve_duration_main(const AxisState& s0, const AxisState& sf, const AxisLimits& lim,
                         double duration, MainProfile& out);

//! Appends to `out` the phases that bring `s` back inside the limits (an
//! acceleration beyond its limit, or a velocity beyond or bound to overshoot
//! its limit) and returns the state after them.
AxisState brake(const AxisState& s, const AxisLimits& lim, AxisProfile& out);

}  // namespace autonomy::planning::detail

namespace autonomy::planning::detail {

//! Shortest duration a profile with a (lowered) cruise can have: longer
//! durations are then reachable by solve_duration_main. Infinity if none.
double min_cruise_family_duration(const AxisState& s0, const AxisState& sf, const AxisLimits& lim);

}  // namespace autonomy::planning::detail
