hilrig_test(NAME autonomy_planning_test
  SOURCES axis_solver_test.cpp mpc_test.cpp polynomial_roots_test.cpp trajectory_test.cpp
    time_optimality_test.cpp
  DEPENDS autonomy_planning
  LABELS unit)
target_include_directories(autonomy_planning_test PRIVATE ${PROJECT_SOURCE_DIR}/autonomy/planning/src)
target_compile_definitions(autonomy_planning_test PRIVATE HILRIG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

hilrig_test(NAME autonomy_planning_slow_test
  SOURCES planner_slow_test.cpp
  DEPENDS autonomy_planning
  LABELS slow
  TIMEOUT 300)

hilrig_benchmark(NAME autonomy_planning_benchmark
  SOURCES planning_benchmark.cpp
  DEPENDS autonomy_planning)
