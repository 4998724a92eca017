hilrig_test(NAME firmware_bridge_gnss_test
  SOURCES nmea_test.cpp ubx_test.cpp stream_decoder_test.cpp geodetic_test.cpp fix_test.cpp
  DEPENDS firmware_bridge_gnss
  LABELS unit)

hilrig_benchmark(NAME firmware_bridge_gnss_bench
  SOURCES gnss_bench.cpp
  DEPENDS firmware_bridge_gnss)

# libFuzzer target for the NMEA/UBX stream decoder (scripts/fuzz).
hilrig_fuzzer(NAME fuzz_gnss_stream
  SOURCES fuzz/stream_decoder_fuzz.cpp
  DEPENDS firmware_bridge_gnss
  CORPUS fuzz/corpus
  DICT fuzz/nmea.dict)
