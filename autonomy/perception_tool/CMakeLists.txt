# Perception on recorded images (docs/perception-tools.md): `detect` answers
# JSON-lines requests with any detector; `train_colours` writes the colour
# prototypes of the object detector from a few marked images.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
hilrig_module(NAME autonomy_perception_tool
  SOURCES src/camera_catalogue.cpp src/detect_service.cpp src/colour_training.cpp
  DEPENDS autonomy_perception firmware_bridge_params nlohmann_json::nlohmann_json ${OpenCV_LIBS})

hilrig_program(NAME detect SOURCES src/detect_main.cpp DEPENDS autonomy_perception_tool CLI11::CLI11)
target_compile_definitions(detect PRIVATE HILRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hilrig_program(NAME train_colours SOURCES src/train_colours_main.cpp
  DEPENDS autonomy_perception_tool CLI11::CLI11)
