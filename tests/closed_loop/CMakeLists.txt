hilrig_test(NAME closed_loop_test
  SOURCES mpc_on_m100_test.cpp
  DEPENDS autonomy_missions autonomy_planning rig_vehicle rig_world
  LABELS unit)
