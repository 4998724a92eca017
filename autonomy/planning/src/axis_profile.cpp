// Exact integration of constant-jerk phases and evaluation of a profile.
#include <algorithm>
#include <cmath>

#include "autonomy/planning/axis.hpp"
#include "autonomy/planning/result.hpp"

namespace autonomy::planning {

double AxisProfile::duration() const {
  double d = 0.0;
  for (std::size_t i = 0; i < count; ++i) d += phases[i].duration;
  return d;
}

double AxisProfile::brake_duration() const {
  double d = 0.0;
  for (std::size_t i = 0; i < brake_count; ++i) d += phases[i].duration;
  return d;
}

AxisState AxisProfile::state_at(double t) const {
  AxisState s = start;
  if (t <= 0.0) return s;
  for (std::size_t i = 0; i < count; ++i) {
    const Phase& ph = phases[i];
    if (t <= ph.duration) return integrate(s, t, ph.jerk);
    s = integrate(s, ph.duration, ph.jerk);
    t -= ph.duration;
  }
  return integrate(s, t, 0.0);
}

void AxisProfile::push(double duration, double jerk) {
  if (count < kMaxPhases) phases[count++] = {duration, jerk};
}

const char* to_string(Result r) {
  switch (r) {
    case Result::kOk:
      return "ok";
    case Result::kInvalidInput:
      return "invalid_input";
    case Result::kTargetInfeasible:
      return "target_infeasible";
    case Result::kNoSolution:
      return "no_solution";
    case Result::kSyncInfeasible:
      return "sync_infeasible";
  }
  return "unknown";
}

}  // namespace autonomy::planning
