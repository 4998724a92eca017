#pragma once
// Independent checks of planned profiles, shared by the planner tests: they
// integrate the phases themselves and look at every velocity extremum.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include "autonomy/planning/axis.hpp"

namespace autonomy::planning::testing {

//! Largest excess of |v| or |a| over the limits on the main (post-brake) part.
inline double limit_excess(const AxisProfile& prof, const AxisLimits& lim) {
  AxisState s = prof.start;
  double worst = 0.0;
  auto look = [&](const AxisState& x, bool checked) {
    if (!checked) return;
    worst = std::max({worst, x.v - lim.v_max, lim.v_min - x.v, x.a - lim.a_max, lim.a_min - x.a});
  };
  for (std::size_t i = 0; i < prof.count; ++i) {
    const Phase& ph = prof.phases[i];
    const bool main = i >= prof.brake_count;
    if (std::abs(ph.jerk) > lim.j_max * (1.0 + 1e-12)) worst = std::max(worst, 1.0);
    if (ph.duration < 0.0) worst = std::max(worst, -ph.duration);
    if (ph.jerk != 0.0) {
      const double t_ext = -s.a / ph.jerk;
      if (t_ext > 0.0 && t_ext < ph.duration) look(integrate(s, t_ext, ph.jerk), main);
    }
    s = integrate(s, ph.duration, ph.jerk);
    look(s, main || i + 1 == prof.brake_count);
  }
  return worst;
}

//! Largest difference between the profile's final state and `target`.
inline double final_error(const AxisProfile& prof, const AxisState& target) {
  AxisState s = prof.start;
  for (std::size_t i = 0; i < prof.count; ++i) {
    s = integrate(s, prof.phases[i].duration, prof.phases[i].jerk);
  }
  return std::max({std::abs(s.p - target.p), std::abs(s.v - target.v), std::abs(s.a - target.a)});
}

//! Largest |p| at the phase boundaries (the scale of position rounding).
inline double travel(const AxisProfile& prof) {
  AxisState s = prof.start;
  double worst = std::abs(s.p);
  for (std::size_t i = 0; i < prof.count; ++i) {
    s = integrate(s, prof.phases[i].duration, prof.phases[i].jerk);
    worst = std::max(worst, std::abs(s.p));
  }
  return worst;
}

//! An integer from the environment, or `fallback`.
inline long env_or(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? std::strtol(v, nullptr, 10) : fallback;
}

//! A random instance: limits (asymmetric), start (sometimes outside the
//! limits), target (sometimes moving and accelerating).
struct Instance {
  AxisLimits lim;
  AxisState start;
  AxisState target;
};

inline Instance random_instance(std::mt19937_64& rng, bool allow_outside = true) {
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  auto coin = [&](double p) { return u(0.0, 1.0) < p; };
  Instance in;
  in.lim.v_max = u(0.3, 10.0);
  in.lim.v_min = coin(0.3) ? -in.lim.v_max : -u(0.3, 10.0);
  in.lim.a_max = u(0.3, 10.0);
  in.lim.a_min = coin(0.3) ? -in.lim.a_max : -u(0.3, 10.0);
  in.lim.j_max = u(0.3, 50.0);
  const AxisLimits& l = in.lim;
  const double outside = allow_outside && coin(0.1) ? 1.5 : 1.0;
  in.start.p = u(-30.0, 30.0);
  in.start.v = coin(0.2) ? 0.0 : u(l.v_min * outside, l.v_max * outside);
  in.start.a = coin(0.3) ? 0.0 : u(l.a_min * outside, l.a_max * outside);
  in.target.p = coin(0.1) ? in.start.p + u(-0.1, 0.1) : u(-30.0, 30.0);
  in.target.v = coin(0.3) ? 0.0 : u(l.v_min, l.v_max);
  in.target.a = coin(0.5) ? 0.0 : u(l.a_min, l.a_max);
  return in;
}

}  // namespace autonomy::planning::testing
