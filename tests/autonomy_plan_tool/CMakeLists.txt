hilrig_test(NAME autonomy_plan_tool_test
  SOURCES plan_request_test.cpp
  DEPENDS autonomy_plan_tool autonomy_planning nlohmann_json::nlohmann_json
  LABELS unit)

hilrig_test(NAME autonomy_plan_tool_process_test
  SOURCES plan_trajectory_process_test.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS integration)
add_dependencies(autonomy_plan_tool_process_test plan-trajectory)

# libFuzzer target for the request parser and the planner behind it (scripts/fuzz).
hilrig_fuzzer(NAME fuzz_plan_request
  SOURCES fuzz/plan_request_fuzz.cpp
  DEPENDS autonomy_plan_tool nlohmann_json::nlohmann_json
  CORPUS fuzz/corpus
  DICT fuzz/plan_request.dict)
