hilrig_test(NAME rig_devices_fc_test
  SOURCES flight_controller_emulator_test.cpp flight_controller_params_test.cpp
  DEPENDS rig_devices
  LABELS unit)
target_compile_definitions(rig_devices_fc_test PRIVATE HILRIG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
