hilrig_module(NAME rig_supervisor
  SOURCES src/child_process.cpp
  DEPENDS Threads::Threads)
