# The parts of a run (rig/app): judges, the period pump, the ground station,
# the scenario builder, the report writer, the treasure-hunt judge on a scripted
# world and the treasure hunt's scene, without spawning a process.
hilrig_test(NAME rig_app_parts_test
  SOURCES judge_test.cpp period_pump_test.cpp ground_station_test.cpp scenario_builder_test.cpp
          device_schedule_test.cpp run_folder_test.cpp treasure_hunt_judge_test.cpp
          treasure_hunt_scene_test.cpp
  DEPENDS rig_app ${OpenCV_LIBS} opencv_calib3d
  LABELS unit)
# The scene test projects outlines with OpenCV as tests/rig_render does (outline_truth.hpp).
target_include_directories(rig_app_parts_test PRIVATE ${OpenCV_INCLUDE_DIRS}
                           ${CMAKE_CURRENT_SOURCE_DIR}/../rig_render)
