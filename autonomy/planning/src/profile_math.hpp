#pragma once
// Building blocks shared by the profile solvers (internal).

#include <algorithm>
#include <array>
#include <cmath>

#include "autonomy/planning/axis.hpp"

namespace autonomy::planning::detail {

//! The seven main phases: durations and jerks.
struct MainProfile {
  std::array<double, 7> t{};  //!< durations [s]
  std::array<double, 7> j{};  //!< jerks [m/s^3]
  double duration() const {
    double d = 0.0;
    for (double x : t) d += x;
    return d;
  }
};

//! Minimum-time change of velocity and acceleration, ignoring position:
//! jerk, 0, -jerk for t1, t2 (plateau at an acceleration limit), t3. One
//! acceleration ramp up (or down) to a peak, an optional plateau at the
//! acceleration limit, and a ramp to the final acceleration: the phase-wise
//! velocity gains sum to dv = (2 A^2 - a0^2 - a1^2) / (2 s j) for peak A and
//! first-ramp jerk s j, which gives A in closed form.
struct VelocityChange {
  double jerk = 0.0;  //!< jerk of the first phase [m/s^3]
  double t1 = 0.0;    //!< first ramp [s]
  double t2 = 0.0;    //!< plateau at the acceleration limit [s]
  double t3 = 0.0;    //!< second ramp [s]
  double peak = 0.0;  //!< acceleration after the first ramp [m/s^2]
  double duration() const { return t1 + t2 + t3; }
};

//! From (v0, a0) to (v1, a1); a0 and a1 must lie within the limits. Inline:
//! the synchronisation evaluates it in its inner loop.
inline VelocityChange velocity_change(double v0, double a0, double v1, double a1,
                                      const AxisLimits& lim) {
  const double j = lim.j_max;
  // Velocity reached by ramping straight from a0 to a1 with jerk +-j.
  const double ramp_jerk = a1 >= a0 ? j : -j;
  const double v_direct = v0 + (a1 * a1 - a0 * a0) / (2.0 * ramp_jerk);
  VelocityChange c;
  const double dv = v1 - v0;
  const double s = v1 >= v_direct ? 1.0 : -1.0;
  c.jerk = s * j;
  const double a_lim = s > 0 ? lim.a_max : lim.a_min;
  const double peak_sq = 0.5 * (2.0 * s * j * dv + a0 * a0 + a1 * a1);
  double peak = s * std::sqrt(std::max(0.0, peak_sq));
  // The peak lies beyond both end accelerations.
  peak = s > 0 ? std::max({peak, a0, a1}) : std::min({peak, a0, a1});
  if (s * peak > s * a_lim) {
    peak = a_lim;
    c.t2 = std::max(0.0, (dv - (2.0 * peak * peak - a0 * a0 - a1 * a1) / (2.0 * s * j)) / peak);
  }
  c.peak = peak;
  c.t1 = std::max(0.0, (peak - a0) / c.jerk);
  c.t3 = std::max(0.0, (peak - a1) / c.jerk);
  return c;
}

//! Position change of a velocity change that starts at (v0, a0).
inline double velocity_change_distance(const VelocityChange& c, double v0, double a0) {
  AxisState s{0.0, v0, a0};
  s = integrate(s, c.t1, c.jerk);
  s = integrate(s, c.t2, 0.0);
  s = integrate(s, c.t3, -c.jerk);
  return s.p;
}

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

//! Cheap pre-check of a root before polishing: no clearly negative phase.
inline bool plausible(const MainProfile& m) {
  for (double t : m.t) {
    if (!(t > -1e-6)) return false;
  }
  return true;
}

//! Largest magnitude of start and target, used to scale tolerances.
double state_scale(const AxisState& start, const AxisState& target);

}  // namespace autonomy::planning::detail
