hilrig_test(NAME camera_source_test
  SOURCES camera_source_test.cpp
  DEPENDS autonomy_camera_source firmware_bridge_camera
  LABELS integration)

# libFuzzer target for the frame playback reader (scripts/fuzz).
hilrig_fuzzer(NAME fuzz_frame_playback
  SOURCES fuzz/frame_playback_fuzz.cpp
  DEPENDS autonomy_camera_source
  CORPUS fuzz/corpus
  DICT fuzz/frames_csv.dict)
