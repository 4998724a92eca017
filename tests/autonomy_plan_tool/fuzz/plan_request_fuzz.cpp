// libFuzzer target: plan-trajectory's request line parser and the planner
// behind it. The first byte chooses whether the answer samples the trajectory
// (every 0.1 s) or not; the rest is the request line. Every line must get one
// JSON object back with a status, whatever it holds; a slow plan is a timeout
// (libFuzzer's -timeout), which is a bug too.
#include <cstdint>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "autonomy/plan_tool/plan_request.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  autonomy::plan_tool::AnswerOptions options;
  options.sample_period_s = data[0] & 1 ? 0.1 : 0.0;
  const std::string line(reinterpret_cast<const char*>(data + 1), size - 1);
  const std::string answer = autonomy::plan_tool::answer_line(line, options);
  const auto reply = nlohmann::json::parse(answer, nullptr, false);
  if (reply.is_discarded() || !reply.is_object() || !reply.contains("status") ||
      !reply["status"].is_string())
    std::abort();
  return 0;
}
