# DJI OPEN protocol codec (Matrice 100, Onboard-SDK 3.x generation): frames,
# CRCs, streaming parser, AES-256-ECB, typed messages. Pure: no I/O, no clock.
hilrig_module(NAME firmware_bridge_dji
  SOURCES src/crc.cpp src/frame.cpp src/parser.cpp src/aes.cpp src/messages.cpp src/timing.cpp
  DEPENDS
  PRIVATE_DEPENDS firmware_bridge_bytes OpenSSL::Crypto)
