hilrig_test(NAME rig_supervisor_test
  SOURCES child_process_test.cpp
  DEPENDS rig_supervisor
  LABELS integration)
