hilrig_test(NAME rig_render_test
  SOURCES projection_test.cpp pattern_visibility_test.cpp sensor_effects_test.cpp
          appearance_test.cpp camera_faults_test.cpp render_paths_test.cpp render_golden_test.cpp
          shadow_test.cpp held_disk_test.cpp treasure_hunt_test.cpp
  DEPENDS rig_render test_support ${OpenCV_LIBS} opencv_calib3d
  LABELS unit)
# cv::fisheye and cv::projectPoints (calib3d) are the independent truth for the lens models;
# the top level finds OpenCV with core imgproc imgcodecs videoio, and calib3d comes with them.
target_include_directories(rig_render_test PRIVATE ${OpenCV_INCLUDE_DIRS})

hilrig_test(NAME rig_camera_device_test
  SOURCES camera_device_test.cpp
  DEPENDS rig_render firmware_bridge_camera ${OpenCV_LIBS} opencv_calib3d
  LABELS integration)
target_include_directories(rig_camera_device_test PRIVATE ${OpenCV_INCLUDE_DIRS})
