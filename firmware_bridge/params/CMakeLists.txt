hilrig_module(NAME firmware_bridge_params
  SOURCES src/parameter_file.cpp
  DEPENDS yaml-cpp)
