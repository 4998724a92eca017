hilrig_test(NAME camera_source_test
  SOURCES camera_source_test.cpp
  DEPENDS autonomy_camera_source firmware_bridge_camera
  LABELS integration)
