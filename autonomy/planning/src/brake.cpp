// Braking a start state back into the limits. An acceleration beyond its
// limit is ramped back at full jerk; a velocity beyond its limit, or one that
// will overshoot it however hard the acceleration is ramped down
// (v + a|a| / 2j past the limit), is brought to (v_lim, 0) by a minimum-time
// velocity change; one already returning ramps its acceleration down until it
// is back. Afterwards the state is one the main solvers accept.
#include <cmath>

#include "solvers.hpp"

namespace autonomy::planning::detail {

AxisState brake(const AxisState& s_in, const AxisLimits& lim, AxisProfile& out) {
  AxisState s = s_in;
  const double j = lim.j_max;
  const double eps = 1e-12 * (1.0 + std::abs(lim.a_max) + std::abs(lim.a_min));
  if (s.a > lim.a_max + eps || s.a < lim.a_min - eps) {
    const double a_to = s.a > lim.a_max ? lim.a_max : lim.a_min;
    const double jerk = s.a > lim.a_max ? -j : j;
    const double t = (a_to - s.a) / jerk;
    out.push(t, jerk);
    s = integrate(s, t, jerk);
    s.a = a_to;  // exact, against rounding
  }
  const double v_eps = 1e-12 * (1.0 + std::abs(lim.v_max) + std::abs(lim.v_min));
  // Velocity reached when the acceleration is ramped to zero as fast as possible.
  const double v_settle = s.v + s.a * std::abs(s.a) / (2.0 * j);
  if (v_settle > lim.v_max + v_eps || v_settle < lim.v_min - v_eps) {
    const double v_to = v_settle > lim.v_max ? lim.v_max : lim.v_min;
    const VelocityChange c = velocity_change(s.v, s.a, v_to, 0.0, lim);
    out.push(c.t1, c.jerk);
    out.push(c.t2, 0.0);
    out.push(c.t3, -c.jerk);
    s = integrate(integrate(integrate(s, c.t1, c.jerk), c.t2, 0.0), c.t3, -c.jerk);
    s.v = v_to;
    s.a = 0.0;
  } else if (s.v > lim.v_max + v_eps || s.v < lim.v_min - v_eps) {
    // Beyond the limit but already returning: ramp the acceleration towards
    // zero at full jerk (which leaves v_settle, inside the limits, unchanged)
    // until the velocity is back at the limit.
    const double v_to = s.v > lim.v_max ? lim.v_max : lim.v_min;
    const double sa = s.a > 0.0 ? 1.0 : -1.0;
    const double disc = std::max(0.0, s.a * s.a - 2.0 * sa * j * (v_to - s.v));
    const double t = std::max(0.0, (std::abs(s.a) - std::sqrt(disc)) / j);
    out.push(t, -sa * j);
    s = integrate(s, t, -sa * j);
    s.v = v_to;
  }
  return s;
}

}  // namespace autonomy::planning::detail
