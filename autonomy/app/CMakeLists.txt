hilrig_module(NAME autonomy_app
  SOURCES src/autonomy_config.cpp src/command_composition.cpp src/downlink_composer.cpp
          src/fc_clock_port.cpp src/fc_state.cpp src/gnss_correction.cpp src/onboard_app.cpp
          src/periodic_schedule.cpp src/step_inputs.cpp src/step_trigger.cpp
          src/target_tracker.cpp src/navigation_history.cpp src/object_tracker.cpp
          src/treasure_hunt_runner.cpp
  DEPENDS autonomy_drivers autonomy_missions autonomy_perception autonomy_perception_tool
          autonomy_estimation
          autonomy_camera_source autonomy_planning firmware_bridge_field_frame
          firmware_bridge_telemetry firmware_bridge_transport firmware_bridge_params CLI11::CLI11)

hilrig_program(NAME autonomy SOURCES src/main.cpp DEPENDS autonomy_app firmware_bridge_program)
