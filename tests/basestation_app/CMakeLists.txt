hilrig_test(NAME basestation_app_test
  SOURCES correction_averager_test.cpp
  DEPENDS basestation_app
  LABELS unit)

# The real program over a real pty against the rig's emulated receiver.
hilrig_test(NAME basestation_process_test
  SOURCES basestation_process_test.cpp
  DEPENDS rig_devices rig_supervisor firmware_bridge_telemetry firmware_bridge_transport
  LABELS integration
  TIMEOUT 120)
add_dependencies(basestation_process_test basestation)
