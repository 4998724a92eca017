# The GNSS receiver driver shared by the base station and the autonomy: the
# gnss codec's stream decoder behind a reopening serial port.
hilrig_module(NAME firmware_bridge_gnss_driver
  SOURCES src/gnss_driver.cpp
  DEPENDS firmware_bridge_gnss firmware_bridge_params firmware_bridge_transport)
