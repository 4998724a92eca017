# The autonomy's camera input, chosen by URI: stream:// (the rig or a camera
# gateway, over firmware_bridge/camera), file:// (a recorded PNG sequence),
# v4l2:// (a real camera through OpenCV's VideoCapture).
hilrig_module(NAME autonomy_camera_source
  SOURCES
    src/camera_source.cpp
    src/stream_source.cpp
    src/file_source.cpp
    src/v4l2_source.cpp
  DEPENDS firmware_bridge_camera ${OpenCV_LIBS})
target_include_directories(autonomy_camera_source SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
