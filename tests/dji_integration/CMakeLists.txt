# The DJI driver against the emulated N1: on a virtual clock (unit) and over a
# real pty with the real transports (integration).
hilrig_test(NAME dji_driver_test
  SOURCES dji_driver_test.cpp
  DEPENDS autonomy_drivers rig_devices
  LABELS unit)
target_compile_definitions(dji_driver_test PRIVATE HILRIG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

hilrig_test(NAME dji_pty_test
  SOURCES dji_pty_test.cpp
  DEPENDS autonomy_drivers rig_devices firmware_bridge_transport
  LABELS integration
  TIMEOUT 90)
target_compile_definitions(dji_pty_test PRIVATE HILRIG_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
