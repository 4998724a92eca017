hilrig_module(NAME firmware_bridge_payload
  SOURCES src/payload_codec.cpp
  DEPENDS firmware_bridge_transport
  PRIVATE_DEPENDS firmware_bridge_bytes)
