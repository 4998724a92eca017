hilrig_test(NAME firmware_bridge_program_test
  SOURCES program_test.cpp
  DEPENDS firmware_bridge_program firmware_bridge_params
  LABELS unit)
