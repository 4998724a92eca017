# Device emulators of the rig: each one is the device as seen from its wire,
# fed simulated time by the caller. Files per device: <device>_*.
hilrig_module(NAME rig_devices
  SOURCES
    src/flight_controller_emulator.cpp
    src/flight_controller_link.cpp
    src/flight_controller_params.cpp
    src/foot_switch_emulator.cpp
    src/gnss_receiver_emulator.cpp
    src/payload_node_emulator.cpp
    src/radio_relay.cpp
  DEPENDS firmware_bridge_dji firmware_bridge_gnss firmware_bridge_footswitch
          firmware_bridge_payload firmware_bridge_params firmware_bridge_transport rig_sensors
          Eigen3::Eigen)
