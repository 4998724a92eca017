hilrig_test(NAME rig_faults_test
  SOURCES fault_schedule_test.cpp fault_effects_test.cpp n1_estimate_test.cpp fault_inject_test.cpp
  DEPENDS rig_faults rig_aircraft rig_devices rig_sensors rig_vehicle rig_world
          firmware_bridge_dji firmware_bridge_footswitch firmware_bridge_gnss
          firmware_bridge_payload
  LABELS unit)

hilrig_test(NAME rig_faults_pty_test
  SOURCES serial_faults_pty_test.cpp
  DEPENDS rig_faults firmware_bridge_transport
  LABELS integration)

# camera_disconnect as `rig run` binds it, on the camera's Unix socket, read by the
# autonomy's FrameClient in another thread: EOF, nothing, the return's first frame.
hilrig_test(NAME rig_faults_camera_test
  SOURCES camera_disconnect_test.cpp
  DEPENDS rig_app firmware_bridge_camera
  LABELS integration)
