hilrig_test(NAME firmware_bridge_footswitch_test
  SOURCES footswitch_codec_test.cpp
  DEPENDS firmware_bridge_footswitch
  LABELS unit)
