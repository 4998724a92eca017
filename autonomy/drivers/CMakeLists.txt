hilrig_module(NAME autonomy_drivers
  SOURCES src/gnss_driver.cpp src/foot_switch_driver.cpp src/payload_node_driver.cpp
  DEPENDS firmware_bridge_gnss firmware_bridge_footswitch firmware_bridge_payload
          firmware_bridge_transport firmware_bridge_params)
