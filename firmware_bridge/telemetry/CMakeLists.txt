hilrig_module(NAME firmware_bridge_telemetry
  SOURCES src/downlink.cpp
  DEPENDS nlohmann_json::nlohmann_json)
