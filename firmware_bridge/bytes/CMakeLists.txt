# Byte-level helpers every codec shares: little-endian loads and stores, and the
# CRC-32 of the reflected polynomial 0x04C11DB7 (ISO-HDLC and the register update
# other variants, such as DJI's, are built on). Pure: no I/O.
hilrig_module(NAME firmware_bridge_bytes SOURCES src/crc32.cpp)
