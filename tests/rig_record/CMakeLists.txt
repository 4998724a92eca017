hilrig_test(NAME rig_record_unit_test
  SOURCES crc32_test.cpp recorder_test.cpp mcap_reader_test.cpp csv_series_writer_test.cpp
  DEPENDS rig_record
  LABELS unit)

# Writes the synthetic recording; the integration tests run it as a child process.
add_executable(mcap_test_writer mcap_test_writer.cpp)
target_link_libraries(mcap_test_writer PRIVATE hilrig_warnings rig_record)
set_target_properties(mcap_test_writer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
