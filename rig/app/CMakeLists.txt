hilrig_module(NAME rig_app
  SOURCES src/run_session.cpp src/autonomy_config_writer.cpp src/mav_cameras.cpp
          src/radio_network.cpp src/mav_payload.cpp
  DEPENDS rig_aircraft rig_clock rig_devices rig_faults rig_payload rig_record rig_render rig_scenario rig_supervisor rig_vehicle rig_world
          firmware_bridge_field_frame firmware_bridge_telemetry firmware_bridge_transport nlohmann_json::nlohmann_json)

hilrig_program(NAME rig SOURCES src/main.cpp DEPENDS rig_app firmware_bridge_program CLI11::CLI11)
target_compile_definitions(rig PRIVATE HILRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
