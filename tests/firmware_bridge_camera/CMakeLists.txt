hilrig_test(NAME camera_codec_test
  SOURCES frame_codec_test.cpp
  DEPENDS firmware_bridge_camera
  LABELS unit)

hilrig_test(NAME camera_stream_test
  SOURCES frame_stream_test.cpp
  DEPENDS firmware_bridge_camera Threads::Threads
  LABELS integration)

# libFuzzer targets (scripts/fuzz): the frame decoder, and the client over a Unix socket.
hilrig_fuzzer(NAME fuzz_camera_frame
  SOURCES fuzz/frame_codec_fuzz.cpp
  DEPENDS firmware_bridge_camera
  CORPUS fuzz/corpus)
hilrig_fuzzer(NAME fuzz_camera_client
  SOURCES fuzz/frame_client_fuzz.cpp
  DEPENDS firmware_bridge_camera
  CORPUS fuzz/corpus_client)
