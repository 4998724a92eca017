hilrig_module(NAME firmware_bridge_program
  SOURCES src/program.cpp
  DEPENDS firmware_bridge_params)
