# Frame stream: the codec of rendered camera frames, the rig's frame server and
# the autonomy's frame client, over TCP or Unix stream sockets.
hilrig_module(NAME firmware_bridge_camera
  SOURCES
    src/frame_codec.cpp
    src/stream_socket.cpp
    src/frame_server.cpp
    src/frame_client.cpp
  DEPENDS firmware_bridge_bytes firmware_bridge_transport)
