hilrig_module(NAME firmware_bridge_params
  SOURCES src/parameter_file.cpp src/structure_check.cpp
  DEPENDS yaml-cpp)
