# The live view of a run: the recording's channels over the Foxglove WebSocket
# protocol (docs/live.md). Boost.Beast and Boost.Asio, header-only. The viewer
# page of web/ is compiled in (cmake/embed_web_assets.cmake).
find_package(Boost 1.74 REQUIRED)
set(web_files ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html ${CMAKE_CURRENT_SOURCE_DIR}/web/view.js)
set(web_source ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_custom_command(
  OUTPUT ${web_source}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${web_files}" -DOUT=${web_source}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  VERBATIM
  DEPENDS ${web_files} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_web_assets.cmake
  COMMENT "Embedding the live view's page")
hilrig_module(NAME rig_live
  SOURCES src/ws_protocol.cpp src/live_server.cpp ${web_source}
  DEPENDS rig_record firmware_bridge_bytes firmware_bridge_params Threads::Threads
  PRIVATE_DEPENDS Boost::headers nlohmann_json::nlohmann_json)
# Asio's handler recycling uses std::atomic_thread_fence, which GCC warns is
# invisible to ThreadSanitizer (-Wtsan); the warning is Asio's, not ours.
if(HILRIG_TSAN)
  target_compile_options(rig_live PRIVATE -Wno-tsan)
endif()
