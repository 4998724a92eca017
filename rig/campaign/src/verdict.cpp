#include "rig/campaign/verdict.hpp"

#include <cmath>
#include <cstdio>

namespace rig::campaign {
namespace {

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

// The figure a limit names: result.json's, or the executor's max_height_m from run.json.
std::optional<double> figure(const std::string& key, const nlohmann::json& result,
                             const nlohmann::json& record) {
  const nlohmann::json& from = key == "max_height_m" ? record : result;
  if (!from.contains(key) || !from[key].is_number()) return std::nullopt;
  return from[key].get<double>();
}

void check_expectation(const RunSpec& spec, const nlohmann::json& result,
                       const nlohmann::json& record, RunVerdict& v) {
  const std::string& outcome = v.outcome;
  switch (spec.expect) {
    case Expectation::landed:
    case Expectation::completed:
    case Expectation::aborted:
      if (outcome != to_string(spec.expect))
        v.reasons.push_back("expected " + to_string(spec.expect) + ", got " + outcome);
      break;
    case Expectation::survived: {
      if (outcome == "crashed") v.reasons.push_back("expected to survive, crashed");
      const auto h = figure("max_height_m", result, record);
      if (h && *h > spec.ceiling_m)
        v.reasons.push_back("above the ceiling: " + number_text(*h) + " m > " +
                            number_text(spec.ceiling_m) + " m");
      break;
    }
  }
}

}  // namespace

RunVerdict judge_run(const RunSpec& spec, const std::optional<nlohmann::json>& result,
                     const nlohmann::json& record) {
  RunVerdict v;
  if (!result) {
    v.outcome = "no result";
    v.reasons.push_back("rig ended without result.json (" + record.value("exit", std::string("?")) +
                        "), see rig.log");
    return v;
  }
  v.outcome = result->value("outcome", std::string("?"));
  check_expectation(spec, *result, record, v);
  for (const auto& l : spec.limits) {
    const auto value = figure(l.key, *result, record);
    if (!value) {
      v.reasons.push_back(l.key + ": no value");
    } else if ((l.min && *value < *l.min) || (l.max && *value > *l.max)) {
      v.reasons.push_back(l.key + " = " + number_text(*value) + " outside [" +
                          (l.min ? number_text(*l.min) : std::string("-inf")) + ", " +
                          (l.max ? number_text(*l.max) : std::string("inf")) + "]");
    }
  }
  v.passed = v.reasons.empty();
  return v;
}

Interval wilson_interval(int passed, int n, double z) {
  if (n <= 0) return {0.0, 1.0};
  const double nn = n;
  const double p = passed / nn;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denominator;
  // At 0 and n passed the bounds are exactly 0 and 1; the formula leaves rounding there
  // (2.8e-17 at 0 of 6), which a plot's error bar then reads as a negative length.
  return {passed <= 0 ? 0.0 : std::max(0.0, centre - half),
          passed >= n ? 1.0 : std::min(1.0, centre + half)};
}

}  // namespace rig::campaign
