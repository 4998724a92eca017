hilrig_module(NAME rig_scenario
  SOURCES src/scenario.cpp src/physical_checks.cpp
  DEPENDS firmware_bridge_params rig_clock rig_world Eigen3::Eigen)
