#pragma once
// One request line of plan-trajectory in, one answer line out (docs/planning.md).

#include <string>

namespace autonomy::plan_tool {

//! Options of the answers.
struct AnswerOptions {
  double sample_period_s = 0.0;  //!< > 0: add the planned states every this many seconds
};

//! Answers one JSON request line with one JSON line (no newline); never
//! throws: malformed input gives {"status": "error", "message": ...}.
std::string answer_line(const std::string& line, const AnswerOptions& options = {});

}  // namespace autonomy::plan_tool
