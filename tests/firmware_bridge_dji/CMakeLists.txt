hilrig_test(NAME firmware_bridge_dji_test
  SOURCES crc_test.cpp frame_test.cpp parser_test.cpp aes_test.cpp messages_test.cpp
    golden_vectors_test.cpp alloc_counter.cpp
  DEPENDS firmware_bridge_dji
  LABELS unit)

hilrig_benchmark(NAME bench_dji
  SOURCES dji_bench.cpp
  DEPENDS firmware_bridge_dji)

# libFuzzer target for the frame parser (and the message decoders behind it);
# scripts/fuzz builds and runs it.
hilrig_fuzzer(NAME fuzz_dji_parser
  SOURCES fuzz/parser_fuzz.cpp
  DEPENDS firmware_bridge_dji
  CORPUS fuzz/corpus)
