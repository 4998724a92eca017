hilrig_test(NAME firmware_bridge_payload_test
  SOURCES payload_codec_test.cpp
  DEPENDS firmware_bridge_payload
  LABELS unit)

# libFuzzer target for the codec behind the CAN frame decoder (scripts/fuzz).
hilrig_fuzzer(NAME fuzz_payload_codec
  SOURCES fuzz/payload_codec_fuzz.cpp
  DEPENDS firmware_bridge_payload
  CORPUS fuzz/corpus)
