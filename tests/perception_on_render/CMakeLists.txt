# The autonomy's perception evaluated on the rig's rendered images: a test may
# use both sides (the programs never include each other).
hilrig_test(NAME perception_on_render_test
  SOURCES detection_envelope_test.cpp
  DEPENDS autonomy_perception rig_render ${OpenCV_LIBS}
  LABELS unit
  TIMEOUT 600)

# perception_evaluation: the evaluation report of the detector on a seeded set
# of rendered frames (docs/perception.md, "Evaluation").
hilrig_program(NAME perception_evaluation SOURCES perception_evaluation.cpp
  DEPENDS autonomy_perception rig_render firmware_bridge_params ${OpenCV_LIBS} CLI11::CLI11
    nlohmann_json::nlohmann_json)
target_compile_definitions(perception_evaluation PRIVATE HILRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

hilrig_test(NAME perception_evaluation_process_test
  SOURCES perception_evaluation_process_test.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 600)
add_dependencies(perception_evaluation_process_test perception_evaluation)

# c3_perception_evaluation: the Challenge 3 object and drop-box detectors on seeded
# rendered frames (docs/perception.md, "Challenge 3 evaluation").
hilrig_program(NAME c3_perception_evaluation SOURCES c3_perception_evaluation.cpp
  DEPENDS autonomy_perception autonomy_perception_tool rig_render firmware_bridge_params
    ${OpenCV_LIBS} CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(c3_perception_evaluation PRIVATE HILRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

hilrig_test(NAME c3_detect_process_test
  SOURCES c3_detect_process_test.cpp
  DEPENDS nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 600)
add_dependencies(c3_detect_process_test c3_perception_evaluation detect train_colours)

hilrig_benchmark(NAME bench_c3_perception SOURCES bench_c3_perception.cpp
  DEPENDS autonomy_perception autonomy_perception_tool rig_render ${OpenCV_LIBS})
if(TARGET bench_c3_perception)
  target_compile_definitions(bench_c3_perception PRIVATE HILRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The attached-object check on held disks as the rig renders them in flight.
hilrig_test(NAME attached_check_on_render_test
  SOURCES attached_check_test.cpp
  DEPENDS autonomy_perception autonomy_perception_tool rig_render ${OpenCV_LIBS}
  LABELS unit
  TIMEOUT 600)
