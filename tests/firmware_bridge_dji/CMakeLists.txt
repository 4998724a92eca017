hilrig_test(NAME firmware_bridge_dji_test
  SOURCES crc_test.cpp frame_test.cpp parser_test.cpp aes_test.cpp messages_test.cpp
    golden_vectors_test.cpp alloc_counter.cpp
  DEPENDS firmware_bridge_dji
  LABELS unit)

hilrig_benchmark(NAME bench_dji
  SOURCES dji_bench.cpp
  DEPENDS firmware_bridge_dji)

# libFuzzer target for the frame parser (and the message decoders behind it).
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
#     -DHILRIG_BUILD_FUZZERS=ON && cmake --build build-fuzz --target fuzz_dji_parser
#   build-fuzz/fuzz/fuzz_dji_parser -max_total_time=60 tests/firmware_bridge_dji/fuzz/corpus
if(HILRIG_BUILD_FUZZERS AND CMAKE_CXX_COMPILER_ID MATCHES Clang)
  # The codec sources are compiled into the target so libFuzzer sees their coverage.
  # The byte helpers (CRC-32, little-endian) the codec uses go in the same way.
  set(fuzzed_sources)
  set(fuzzed_includes)
  foreach(lib firmware_bridge_dji firmware_bridge_bytes)
    get_target_property(sources ${lib} SOURCES)
    get_target_property(dir ${lib} SOURCE_DIR)
    list(TRANSFORM sources PREPEND ${dir}/)
    list(APPEND fuzzed_sources ${sources})
    list(APPEND fuzzed_includes ${dir}/include)
  endforeach()
  add_executable(fuzz_dji_parser fuzz/parser_fuzz.cpp ${fuzzed_sources})
  target_include_directories(fuzz_dji_parser PRIVATE ${fuzzed_includes})
  target_compile_options(fuzz_dji_parser PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_dji_parser PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_dji_parser PRIVATE hilrig_warnings OpenSSL::Crypto)
  set_target_properties(fuzz_dji_parser PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endif()
