hilrig_test(NAME field_frame_test
  SOURCES field_frame_test.cpp
  DEPENDS firmware_bridge_field_frame
  LABELS unit)
