#pragma once
// Outcome of a planning call, grouped as in Ruckig: >= 0 success, negative errors.

#include <string>

namespace autonomy::planning {

//! Outcome of a planning call.
enum class Result {
  kOk = 0,                   //!< a trajectory was found
  kInvalidInput = -100,      //!< a limit or state is not a finite number or out of its domain
  kTargetInfeasible = -101,  //!< the target state cannot be reached within the limits
  kNoSolution = -102,        //!< no profile found (a numerical failure; reported, never hidden)
  kSyncInfeasible = -103,    //!< an axis cannot arrive at the synchronised time
};

//! Short name of a result ("ok", "invalid_input", ...).
const char* to_string(Result r);

//! Result plus a message that names axis, quantity, value and limit.
struct Status {
  Result result = Result::kOk;  //!< outcome
  std::string message;          //!< empty on success

  bool ok() const { return result == Result::kOk; }
};

}  // namespace autonomy::planning
