# The live view of a run: the recording's channels over the Foxglove WebSocket
# protocol (docs/live.md). Boost.Beast and Boost.Asio, header-only.
find_package(Boost 1.74 REQUIRED)
hilrig_module(NAME rig_live
  SOURCES src/ws_protocol.cpp src/live_server.cpp
  DEPENDS rig_record firmware_bridge_params Threads::Threads
  PRIVATE_DEPENDS Boost::headers nlohmann_json::nlohmann_json)
# Asio's handler recycling uses std::atomic_thread_fence, which GCC warns is
# invisible to ThreadSanitizer (-Wtsan); the warning is Asio's, not ours.
if(HILRIG_TSAN)
  target_compile_options(rig_live PRIVATE -Wno-tsan)
endif()
