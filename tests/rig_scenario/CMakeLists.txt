hilrig_test(NAME rig_scenario_test
  SOURCES scenario_test.cpp
  DEPENDS rig_scenario
  LABELS unit)

# libFuzzer target for the scenario loader and fault schedule validation (scripts/fuzz).
hilrig_fuzzer(NAME fuzz_scenario
  SOURCES fuzz/scenario_fuzz.cpp
  DEPENDS rig_scenario rig_faults
  CORPUS fuzz/corpus
  DICT fuzz/scenario.dict)
