// Minimum-time velocity change with jerk and acceleration limits (no position
// constraint): one acceleration ramp up (or down) to a peak, an optional
// plateau at the acceleration limit, and a ramp to the final acceleration.
// The phase-wise velocity gains sum to dv = (2 A^2 - a0^2 - a1^2) / (2 s j)
// for peak A and first-ramp jerk s j, which gives A in closed form.
#include <algorithm>
#include <cmath>

#include "profile_math.hpp"

namespace autonomy::planning::detail {

double MainProfile::duration() const {
  double d = 0.0;
  for (double x : t) d += x;
  return d;
}

VelocityChange velocity_change(double v0, double a0, double v1, double a1, const AxisLimits& lim) {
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

double velocity_change_distance(const VelocityChange& c, double v0, double a0) {
  AxisState s{0.0, v0, a0};
  s = integrate(s, c.t1, c.jerk);
  s = integrate(s, c.t2, 0.0);
  s = integrate(s, c.t3, -c.jerk);
  return s.p;
}

}  // namespace autonomy::planning::detail
