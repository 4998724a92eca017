hilrig_test(NAME camera_codec_test
  SOURCES frame_codec_test.cpp
  DEPENDS firmware_bridge_camera
  LABELS unit)

hilrig_test(NAME camera_stream_test
  SOURCES frame_stream_test.cpp
  DEPENDS firmware_bridge_camera Threads::Threads
  LABELS integration)
