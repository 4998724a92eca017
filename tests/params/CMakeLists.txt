hilrig_test(NAME params_test
  SOURCES parameter_file_test.cpp models_lint_test.cpp
  DEPENDS firmware_bridge_params
  LABELS unit)

hilrig_test(NAME camera_consistency_test
  SOURCES camera_consistency_test.cpp
  DEPENDS firmware_bridge_params
  LABELS unit)

# libFuzzer target for the parameter file loader (scripts/fuzz).
hilrig_fuzzer(NAME fuzz_parameter_file
  SOURCES fuzz/parameter_file_fuzz.cpp
  DEPENDS firmware_bridge_params
  CORPUS fuzz/corpus
  DICT fuzz/yaml.dict)
