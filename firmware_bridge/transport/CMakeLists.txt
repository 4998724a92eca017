hilrig_module(NAME firmware_bridge_transport
  SOURCES
    src/can_bus.cpp
    src/can_frame.cpp
    src/event_loop.cpp
    src/file_descriptor.cpp
    src/framed_serial_reader.cpp
    src/line_shaper.cpp
    src/serial_port.cpp
    src/udp_endpoint.cpp
    src/uri.cpp
    src/virtual_serial_device.cpp
  DEPENDS Threads::Threads
  PRIVATE_DEPENDS firmware_bridge_bytes)
