hilrig_test(NAME rig_run_test
  SOURCES rig_run_test.cpp
  DEPENDS rig_supervisor nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 600)
# The programs under test must exist before the test runs.
add_dependencies(rig_run_test rig autonomy)
