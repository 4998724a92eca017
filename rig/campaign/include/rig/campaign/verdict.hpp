#pragma once
// Judging a run of a campaign against its entry's expectations, from the files
// the run left (result.json, run.json), and the Wilson score interval of a pass rate.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rig/campaign/run_spec.hpp"

namespace rig::campaign {

struct RunVerdict {
  bool passed = false;
  std::string outcome{};               //!< result.json's outcome, or "no result"
  std::vector<std::string> reasons{};  //!< why it failed, one sentence each
};

//! `result`: result.json (none if rig ended without one); `record`: run.json.
RunVerdict judge_run(const RunSpec& spec, const std::optional<nlohmann::json>& result,
                     const nlohmann::json& record);

//! A binomial proportion's interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 1.0;
};

//! The Wilson score interval of `passed` out of `n` at `z` standard normal deviates
//! (1.959964 for 95 %); [0, 1] for n = 0.
Interval wilson_interval(int passed, int n, double z = 1.959963984540054);

}  // namespace rig::campaign
