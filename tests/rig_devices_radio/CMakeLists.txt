hilrig_test(NAME rig_devices_radio_test
  SOURCES radio_relay_test.cpp
  DEPENDS rig_devices firmware_bridge_transport
  LABELS unit)
