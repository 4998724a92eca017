hilrig_test(NAME devices_emulator_test
  SOURCES emulator_test.cpp
  DEPENDS rig_devices autonomy_drivers nlohmann_json::nlohmann_json
  LABELS unit)

hilrig_test(NAME devices_integration_test
  SOURCES gpsd_test.cpp gnss_end_to_end_test.cpp foot_switch_end_to_end_test.cpp
          payload_node_end_to_end_test.cpp
  DEPENDS rig_devices autonomy_drivers firmware_bridge_transport nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 90)
