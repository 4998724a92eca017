# Drivers of the onboard autonomy for the devices it is wired to. Files per
# device: dji_* (the N1 flight controller), gnss_* (an alias of the shared driver in
# firmware_bridge/gnss_driver), foot_switch_*, payload_node_*.
hilrig_module(NAME autonomy_drivers
  SOURCES
    src/dji_driver.cpp
    src/dji_driver_config.cpp
    src/dji_serial_port.cpp
    src/foot_switch_driver.cpp
    src/payload_node_driver.cpp
  DEPENDS firmware_bridge_dji firmware_bridge_gnss firmware_bridge_gnss_driver firmware_bridge_footswitch
          firmware_bridge_payload firmware_bridge_params firmware_bridge_transport)
