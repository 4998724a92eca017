hilrig_test(NAME autonomy_app_test
  SOURCES gnss_correction_test.cpp step_trigger_test.cpp periodic_schedule_test.cpp
          step_inputs_test.cpp flight_time_limit_test.cpp command_composition_test.cpp
          downlink_composer_test.cpp autonomy_config_test.cpp
  DEPENDS autonomy_app
  LABELS unit)

# The tracker on synthetic frames (tests/autonomy_perception/synthetic_scene.hpp).
hilrig_test(NAME autonomy_app_tracker_test
  SOURCES target_tracker_test.cpp
  DEPENDS autonomy_app perception_synthetic
  LABELS unit
  TIMEOUT 300)

# Challenge 3 perception in the onboard program, on frames the rig renders.
hilrig_test(NAME autonomy_app_object_tracker_test
  SOURCES object_tracker_test.cpp
  DEPENDS autonomy_app autonomy_perception_tool rig_render
  LABELS unit
  TIMEOUT 300)
