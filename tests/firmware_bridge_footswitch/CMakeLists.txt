hilrig_test(NAME firmware_bridge_footswitch_test
  SOURCES footswitch_codec_test.cpp
  DEPENDS firmware_bridge_footswitch
  LABELS unit)

# libFuzzer target for the decoder (scripts/fuzz).
hilrig_fuzzer(NAME fuzz_footswitch
  SOURCES fuzz/footswitch_fuzz.cpp
  DEPENDS firmware_bridge_footswitch
  CORPUS fuzz/corpus)
