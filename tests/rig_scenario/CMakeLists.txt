hilrig_test(NAME rig_scenario_test
  SOURCES scenario_test.cpp
  DEPENDS rig_scenario
  LABELS unit)
