hilrig_test(NAME firmware_bridge_payload_test
  SOURCES payload_codec_test.cpp
  DEPENDS firmware_bridge_payload
  LABELS unit)
