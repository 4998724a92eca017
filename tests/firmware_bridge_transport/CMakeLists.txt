hilrig_test(NAME transport_unit_test
  SOURCES uri_test.cpp line_shaper_test.cpp can_frame_test.cpp event_loop_test.cpp
          framed_serial_reader_test.cpp
  DEPENDS firmware_bridge_transport
  LABELS unit)

hilrig_test(NAME transport_integration_test
  SOURCES serial_pty_test.cpp udp_can_test.cpp
  DEPENDS firmware_bridge_transport
  LABELS integration)

# libFuzzer target for CAN over UDP on loopback sockets (scripts/fuzz).
hilrig_fuzzer(NAME fuzz_udp_can
  SOURCES fuzz/udp_can_fuzz.cpp
  DEPENDS firmware_bridge_transport
  CORPUS fuzz/corpus)
