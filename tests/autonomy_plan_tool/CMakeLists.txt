hilrig_test(NAME autonomy_plan_tool_test
  SOURCES plan_request_test.cpp
  DEPENDS autonomy_plan_tool autonomy_planning nlohmann_json::nlohmann_json
  LABELS unit)

hilrig_test(NAME autonomy_plan_tool_process_test
  SOURCES plan_trajectory_process_test.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS integration)
add_dependencies(autonomy_plan_tool_process_test plan-trajectory)
