# Landing-pattern detection (paper Sec. 4.1): bird's-eye transform, symmetry
# segmentation, circle and cross Hough, overlay confidence, tracking, two cameras.
# calib3d (cv::fisheye, cv::projectPoints, cv::undistortPoints) is not among the
# components the top level asks for, so it is found here again.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
hilrig_module(NAME autonomy_perception
  SOURCES
    src/camera_model.cpp
    src/config.cpp
    src/ground_frame.cpp
    src/region.cpp
    src/birds_eye.cpp
    src/symmetry.cpp
    src/circle_hough.cpp
    src/cross_hough.cpp
    src/overlay.cpp
    src/pattern_detector.cpp
    src/perception_runner.cpp
    src/colour_model.cpp
    src/scaled_birds_eye.cpp
    src/object_detector.cpp
    src/object_config.cpp
    src/drop_box_detector.cpp
    src/drop_box_finder.cpp
  DEPENDS firmware_bridge_camera_model firmware_bridge_params Eigen3::Eigen ${OpenCV_LIBS} Threads::Threads)
