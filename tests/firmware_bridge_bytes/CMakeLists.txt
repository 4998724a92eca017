hilrig_test(NAME firmware_bridge_bytes_test
  SOURCES crc32_test.cpp little_endian_test.cpp
  DEPENDS firmware_bridge_bytes
  LABELS unit)
