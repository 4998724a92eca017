# The campaign engine: file validation, spec hashing, sampling, Wilson
# intervals, verdicts, run-folder bookkeeping and the report (unit); the
# backends with real GNU parallel, a one-node Slurm cluster and a SIGKILL
# midway (integration).
hilrig_test(NAME rig_campaign_test
  SOURCES campaign_file_test.cpp run_spec_test.cpp verdict_test.cpp run_folder_test.cpp
          report_test.cpp
  DEPENDS rig_campaign
  LABELS unit)

hilrig_test(NAME rig_campaign_backends_test
  SOURCES campaign_backends_test.cpp
  DEPENDS rig_campaign rig_supervisor
  LABELS integration
  TIMEOUT 600)
add_dependencies(rig_campaign_backends_test rig autonomy)

# Overhead figures (not run by ctest): the report of a fabricated 100-run campaign.
hilrig_benchmark(NAME bench_campaign_report SOURCES bench_campaign_report.cpp DEPENDS rig_campaign)
if(TARGET bench_campaign_report)
  target_compile_definitions(bench_campaign_report PRIVATE
    HILRIG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HILRIG_TEST_BINARY_DIR="${CMAKE_BINARY_DIR}")
endif()
