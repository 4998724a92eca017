hilrig_test(NAME params_test
  SOURCES parameter_file_test.cpp models_lint_test.cpp
  DEPENDS firmware_bridge_params
  LABELS unit)

hilrig_test(NAME camera_consistency_test
  SOURCES camera_consistency_test.cpp
  DEPENDS firmware_bridge_params
  LABELS unit)
