hilrig_module(NAME rig_scenario
  SOURCES src/scenario.cpp
  DEPENDS firmware_bridge_params Eigen3::Eigen)
