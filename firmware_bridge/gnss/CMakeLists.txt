hilrig_module(NAME firmware_bridge_gnss
  SOURCES src/fix.cpp src/nmea.cpp src/ubx.cpp src/stream_decoder.cpp src/geodetic.cpp
  PRIVATE_DEPENDS firmware_bridge_bytes)
