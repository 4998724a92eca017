# Messages between programs over UDP, one JSON object per datagram: the MAVs'
# telemetry downlink and the base station's GNSS correction broadcast.
hilrig_module(NAME firmware_bridge_telemetry
  SOURCES src/downlink.cpp src/gnss_correction.cpp
  DEPENDS nlohmann_json::nlohmann_json)
