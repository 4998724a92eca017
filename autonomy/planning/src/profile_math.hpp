#pragma once
// Building blocks shared by the profile solvers (internal).

#include <array>

#include "autonomy/planning/axis.hpp"

namespace autonomy::planning::detail {

//! The seven main phases: durations and jerks.
struct MainProfile {
  std::array<double, 7> t{};  //!< durations [s]
  std::array<double, 7> j{};  //!< jerks [m/s^3]
  double duration() const;
};

//! Minimum-time change of velocity and acceleration, ignoring position:
//! jerk, 0, -jerk for t1, t2 (plateau at an acceleration limit), t3.
struct VelocityChange {
  double jerk = 0.0;  //!< jerk of the first phase [m/s^3]
  double t1 = 0.0;    //!< first ramp [s]
  double t2 = 0.0;    //!< plateau at the acceleration limit [s]
  double t3 = 0.0;    //!< second ramp [s]
  double peak = 0.0;  //!< acceleration after the first ramp [m/s^2]
  double duration() const { return t1 + t2 + t3; }
};

//! From (v0, a0) to (v1, a1); a0 and a1 must lie within the limits.
VelocityChange velocity_change(double v0, double a0, double v1, double a1, const AxisLimits& lim);

//! Position change of a velocity change that starts at (v0, a0).
double velocity_change_distance(const VelocityChange& c, double v0, double a0);

//! Tolerances of the profile checks.
struct Tolerance {
  double duration = 1e-12;  //!< a phase may be this much negative and is clamped to 0 [s]
  double state = 1e-7;      //!< accepted final state error, before polishing
  double limit = 1e-9;      //!< accepted limit excess
};

//! Checks a candidate: clamps tiny negative durations, verifies that velocity
//! and acceleration stay within limits everywhere and that the final state is
//! the target. Returns false if the candidate is not valid.
bool check_profile(MainProfile& m, const AxisState& start, const AxisState& target,
                   const AxisLimits& lim, const Tolerance& tol = {});

//! Largest magnitude of start and target, used to scale tolerances.
double state_scale(const AxisState& start, const AxisState& target);

}  // namespace autonomy::planning::detail
