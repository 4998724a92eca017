hilrig_test(NAME telemetry_test
  SOURCES downlink_test.cpp gnss_correction_test.cpp
  DEPENDS firmware_bridge_telemetry
  LABELS unit)
