# Synthetic-scene support shared by the tests and the benchmark.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)
add_library(perception_synthetic STATIC synthetic_scene.cpp)
target_include_directories(perception_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(perception_synthetic PUBLIC autonomy_perception PRIVATE hilrig_warnings)
target_compile_definitions(perception_synthetic PRIVATE
  HILRIG_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")

hilrig_test(NAME autonomy_perception_test
  SOURCES
    camera_model_test.cpp
    region_test.cpp
    symmetry_test.cpp
    pattern_detector_test.cpp
    perception_runner_test.cpp
    perception_to_filter_test.cpp
    overlay_test.cpp
  DEPENDS perception_synthetic firmware_bridge_params autonomy_estimation
  LABELS unit
  TIMEOUT 300)


hilrig_benchmark(NAME bench_perception
  SOURCES bench_perception.cpp
  DEPENDS perception_synthetic)

# Challenge 3 drop-box detector (paper Sec. "Drop Box Detection").
hilrig_test(NAME autonomy_drop_box_test
  SOURCES drop_box_finder_test.cpp
  DEPENDS autonomy_perception firmware_bridge_params ${OpenCV_LIBS}
  LABELS unit
  TIMEOUT 300)

hilrig_benchmark(NAME bench_drop_box
  SOURCES bench_drop_box.cpp
  DEPENDS autonomy_perception ${OpenCV_LIBS})

hilrig_test(NAME autonomy_object_perception_test
  SOURCES colour_model_test.cpp object_detector_test.cpp
  DEPENDS autonomy_perception autonomy_perception_tool firmware_bridge_params ${OpenCV_LIBS}
  LABELS unit
  TIMEOUT 300)
