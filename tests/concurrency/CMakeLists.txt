# The threaded parts driven concurrently over real sockets (the tracker's detector
# threads on live camera streams, radio relays, camera servers): a behaviour test
# everywhere, and the test ThreadSanitizer runs (scripts/build --tsan, label concurrency).
hilrig_test(NAME threaded_parts_test
  SOURCES threaded_parts_test.cpp
  DEPENDS autonomy_app perception_synthetic rig_devices firmware_bridge_camera
          firmware_bridge_transport
  LABELS unit concurrency
  TIMEOUT 300)
