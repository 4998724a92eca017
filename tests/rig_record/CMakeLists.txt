hilrig_test(NAME rig_record_unit_test
  SOURCES recorder_test.cpp mcap_reader_test.cpp csv_series_writer_test.cpp
    run_series_test.cpp recover_test.cpp foxglove_image_test.cpp foxglove_view_test.cpp
    run_recording_test.cpp
  DEPENDS rig_record nlohmann_json::nlohmann_json ${OpenCV_LIBS}
  LABELS unit)
target_include_directories(rig_record_unit_test SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# Writes the synthetic recording; the integration tests run it as a child process.
add_executable(mcap_test_writer mcap_test_writer.cpp)
target_link_libraries(mcap_test_writer PRIVATE hilrig_warnings rig_record)
set_target_properties(mcap_test_writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

# Real processes: the writer program killed with SIGKILL, and the independent
# @mcap/core reader under Node.js (npm ci from mcap_reader/package-lock.json).
hilrig_test(NAME rig_record_integration_test
  SOURCES crash_test.cpp mcap_core_test.cpp
  DEPENDS rig_record nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 60)
add_dependencies(rig_record_integration_test mcap_test_writer)

# scripts/plot_run.py (python3-matplotlib) on a synthetic run folder.
hilrig_test(NAME rig_record_plot_test
  SOURCES plot_run_test.cpp
  DEPENDS rig_record nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 60)

hilrig_benchmark(NAME rig_record_benchmark
  SOURCES recorder_benchmark.cpp
  DEPENDS rig_record)
