# Device emulators of the rig: each one is the device as seen from its wire,
# fed simulated time by the caller. Files per device: <device>_*.
hilrig_module(NAME rig_devices
  SOURCES
    src/flight_controller_params.cpp
    src/flight_controller_emulator.cpp
    src/flight_controller_link.cpp
  DEPENDS firmware_bridge_dji firmware_bridge_params firmware_bridge_transport Eigen3::Eigen)
