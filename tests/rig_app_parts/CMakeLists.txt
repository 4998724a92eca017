# The parts of a run (rig/app): judges, the period pump, the ground station,
# the scenario builder and the report writer, without spawning a process.
hilrig_test(NAME rig_app_parts_test
  SOURCES judge_test.cpp period_pump_test.cpp ground_station_test.cpp scenario_builder_test.cpp
          device_schedule_test.cpp run_folder_test.cpp
  DEPENDS rig_app
  LABELS unit)
