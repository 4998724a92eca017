# cv::fisheye and cv::projectPoints (calib3d) are the independent truth for the lens models.
hilrig_test(NAME firmware_bridge_camera_model_test
  SOURCES lens_test.cpp camera_description_test.cpp
  DEPENDS firmware_bridge_camera_model firmware_bridge_params ${OpenCV_LIBS} opencv_calib3d
  LABELS unit)
target_include_directories(firmware_bridge_camera_model_test PRIVATE ${OpenCV_INCLUDE_DIRS})
