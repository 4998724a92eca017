hilrig_test(NAME firmware_bridge_gnss_test
  SOURCES nmea_test.cpp ubx_test.cpp stream_decoder_test.cpp geodetic_test.cpp fix_test.cpp
  DEPENDS firmware_bridge_gnss
  LABELS unit)
