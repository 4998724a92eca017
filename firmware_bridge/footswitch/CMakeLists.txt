hilrig_module(NAME firmware_bridge_footswitch
  SOURCES src/footswitch_codec.cpp)
