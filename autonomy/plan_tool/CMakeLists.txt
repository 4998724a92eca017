# The planner as a JSON-lines filter (docs/planning.md): a small library with
# the request handling, and the plan-trajectory program around it.
hilrig_module(NAME autonomy_plan_tool
  SOURCES src/plan_request.cpp
  DEPENDS autonomy_planning nlohmann_json::nlohmann_json)

hilrig_program(NAME plan-trajectory
  SOURCES src/main.cpp
  DEPENDS autonomy_plan_tool CLI11::CLI11)
