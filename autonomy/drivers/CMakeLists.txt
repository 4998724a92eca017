# Drivers of the onboard autonomy for the devices it is wired to. Files per
# device: flight_controller_* / dji_* for the DJI N1 flight controller.
hilrig_module(NAME autonomy_drivers
  SOURCES
    src/dji_driver.cpp
    src/dji_driver_config.cpp
    src/dji_serial_port.cpp
  DEPENDS firmware_bridge_dji firmware_bridge_params firmware_bridge_transport)
