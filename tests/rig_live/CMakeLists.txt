find_package(Boost 1.74 REQUIRED)

# The protocol's messages against the spec's layout, and the server in-process
# on loopback with a Boost.Beast client: handshake, subscriptions, bad
# requests, a stalled client. Seconds.
hilrig_test(NAME rig_live_unit_test
  SOURCES ws_protocol_test.cpp live_server_test.cpp
  DEPENDS rig_live Boost::headers nlohmann_json::nlohmann_json
  LABELS unit
  TIMEOUT 60)

# `rig run --live` with real processes: the Foxglove client of
# @foxglove/ws-protocol (ws_client/, npm ci by scripts/setup) gets the recorded
# bytes, run.mcap is the same with and without a client, and a stalled client
# costs the lockstep run nothing. Three short runs.
hilrig_test(NAME rig_live_integration_test
  SOURCES rig_live_test.cpp
  DEPENDS rig_live rig_record rig_supervisor Boost::headers nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300)
add_dependencies(rig_live_integration_test rig autonomy)

# The page the rig serves, in Debian's headless Chromium through playwright-core
# (page_check/, npm ci by scripts/setup), and rig.inject_fault called by
# @foxglove/ws-protocol's client in a real-time run. Two 15 s runs.
hilrig_test(NAME rig_viewer_integration_test
  SOURCES rig_viewer_test.cpp
  DEPENDS rig_record rig_supervisor nlohmann_json::nlohmann_json
  LABELS integration
  TIMEOUT 300)
add_dependencies(rig_viewer_integration_test rig autonomy)
if(HILRIG_TSAN)  # Asio's fences (rig/live/CMakeLists.txt)
  target_compile_options(rig_live_unit_test PRIVATE -Wno-tsan)
  target_compile_options(rig_live_integration_test PRIVATE -Wno-tsan)
endif()
