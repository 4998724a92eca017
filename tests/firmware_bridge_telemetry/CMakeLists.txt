hilrig_test(NAME telemetry_test
  SOURCES downlink_test.cpp gnss_correction_test.cpp
  DEPENDS firmware_bridge_telemetry
  LABELS unit)

# libFuzzer targets for the two datagram decoders (scripts/fuzz).
hilrig_fuzzer(NAME fuzz_downlink
  SOURCES fuzz/downlink_fuzz.cpp
  DEPENDS firmware_bridge_telemetry
  CORPUS fuzz/corpus_downlink
  DICT fuzz/downlink.dict)
hilrig_fuzzer(NAME fuzz_gnss_correction
  SOURCES fuzz/gnss_correction_fuzz.cpp
  DEPENDS firmware_bridge_telemetry
  CORPUS fuzz/corpus_correction
  DICT fuzz/gnss_correction.dict)
