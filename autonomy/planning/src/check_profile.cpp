// Validity of a candidate profile: the solvers produce candidates from roots
// of polynomials, some of which are spurious (negative durations, the wrong
// branch of a square root, a velocity peak beyond the limit); this check is
// what makes a candidate a trajectory.
#include <algorithm>
#include <cmath>

#include "profile_math.hpp"

namespace autonomy::planning::detail {

double state_scale(const AxisState& start, const AxisState& target) {
  return std::max(
      {1.0, std::abs(start.p), std::abs(target.p), std::abs(start.v), std::abs(target.v)});
}

bool check_profile(MainProfile& m, const AxisState& start, const AxisState& target,
                   const AxisLimits& lim, const Tolerance& tol) {
  const double scale = state_scale(start, target);
  AxisState s = start;
  auto v_ok = [&](double v) { return v <= lim.v_max + tol.limit && v >= lim.v_min - tol.limit; };
  for (std::size_t k = 0; k < m.t.size(); ++k) {
    double& t = m.t[k];
    if (!std::isfinite(t) || t < -tol.duration * scale) return false;
    t = std::max(t, 0.0);
    const double j = m.j[k];
    if (j != 0.0) {
      const double t_ext = -s.a / j;  // velocity extremum inside the phase
      if (t_ext > 0.0 && t_ext < t && !v_ok(integrate(s, t_ext, j).v)) return false;
    }
    s = integrate(s, t, j);
    if (!v_ok(s.v)) return false;
    if (s.a > lim.a_max + tol.limit || s.a < lim.a_min - tol.limit) return false;
  }
  const double err = tol.state * scale;
  return std::abs(s.p - target.p) <= err && std::abs(s.v - target.v) <= err &&
         std::abs(s.a - target.a) <= err;
}

}  // namespace autonomy::planning::detail
