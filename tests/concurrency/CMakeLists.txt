# The threaded parts driven concurrently over real sockets (the tracker's detector
# threads on live camera streams, radio relays, camera servers): a behaviour test
# in every build (scripts/test runs every label), and the test ThreadSanitizer runs
# (scripts/test --tsan --label concurrency, .ci/run). One label: gtest_discover_tests
# splits a list of labels into separate properties.
hilrig_test(NAME threaded_parts_test
  SOURCES threaded_parts_test.cpp
  DEPENDS autonomy_app perception_synthetic rig_devices firmware_bridge_camera
          firmware_bridge_transport
  LABELS concurrency
  TIMEOUT 300)
