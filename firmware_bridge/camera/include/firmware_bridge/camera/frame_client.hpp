#pragma once
// The autonomy's end of a camera stream: connects to the rig (or a camera
// gateway), decodes frames and reconnects by itself when the camera goes away,
// as a USB camera that drops off the bus and comes back.

#include <chrono>
#include <cstdint>
#include <vector>

#include "firmware_bridge/camera/frame_codec.hpp"
#include "firmware_bridge/camera/stream_socket.hpp"

namespace firmware_bridge::camera {

struct FrameClientOptions {
  std::chrono::milliseconds reconnect_interval{100};      //!< between connection attempts
  std::size_t max_payload_bytes = std::size_t{64} << 20;  //!< larger frames are rejected as garbage
  std::size_t read_chunk_bytes = 256 * 1024;
};

struct FrameClientStats {
  std::uint64_t connects = 0;
  std::uint64_t connect_failures = 0;
  std::uint64_t disconnects = 0;
  std::uint64_t frames_skipped = 0;  //!< older frames latest() discarded (reader-side drops)
};

class FrameClient {
 public:
  using Clock = std::chrono::steady_clock;
  explicit FrameClient(const DeviceUri& address, FrameClientOptions options = {});

  //! Waits up to `timeout` for the next frame in order; false when none came.
  bool next(Frame& out, std::chrono::milliseconds timeout);
  //! Waits up to `timeout` for frames, then returns the newest one received (a
  //! reader that only wants the current image); older ones are counted as skipped.
  bool latest(Frame& out, std::chrono::milliseconds timeout);

  bool connected() const { return fd_.valid(); }
  //! The socket, for an event loop (-1 while disconnected).
  int fd() const { return fd_.get(); }
  const DeviceUri& address() const { return address_; }
  const DecoderStats& decoder_stats() const { return decoder_.stats(); }
  const FrameClientStats& stats() const { return stats_; }

 private:
  void try_connect();
  //! Reads what is available; false when the connection dropped.
  bool read_available();
  void disconnect();

  DeviceUri address_;
  FrameClientOptions options_;
  FileDescriptor fd_;
  FrameDecoder decoder_;
  std::vector<std::uint8_t> chunk_;
  Clock::time_point next_attempt_{};
  FrameClientStats stats_;
};

}  // namespace firmware_bridge::camera
