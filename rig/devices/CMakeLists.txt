hilrig_module(NAME rig_devices
  SOURCES src/gnss_receiver_emulator.cpp src/foot_switch_emulator.cpp src/payload_node_emulator.cpp
  DEPENDS firmware_bridge_gnss firmware_bridge_footswitch firmware_bridge_payload
          firmware_bridge_params rig_sensors Eigen3::Eigen)
