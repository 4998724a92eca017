hilrig_module(NAME rig_app
  SOURCES src/run_session.cpp src/autonomy_config_writer.cpp src/mav_cameras.cpp
          src/radio_network.cpp src/mav_payload.cpp src/mav_devices.cpp src/scenario_builder.cpp
          src/judge.cpp src/treasure_hunt_judge.cpp src/period_pump.cpp src/ground_station.cpp
          src/run_report.cpp src/autonomy_process.cpp src/run_records.cpp src/run_folder.cpp
  DEPENDS rig_aircraft rig_clock rig_devices rig_faults rig_live rig_payload rig_record rig_render rig_scenario rig_supervisor rig_vehicle rig_world
          firmware_bridge_field_frame firmware_bridge_telemetry firmware_bridge_transport nlohmann_json::nlohmann_json)

hilrig_program(NAME rig SOURCES src/main.cpp DEPENDS rig_app rig_campaign firmware_bridge_program CLI11::CLI11)
target_compile_definitions(rig PRIVATE HILRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
