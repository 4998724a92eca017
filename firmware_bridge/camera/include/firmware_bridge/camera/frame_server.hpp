#pragma once
// The rig's end of a camera stream: listens on a tcp or unix address and sends
// every published frame to each connected reader.
//
//   realtime  publish() never blocks. Each reader has a queue of `queue_frames`
//             frames; when a slow reader's queue is full the oldest frame not yet
//             started is dropped and counted (per reader, and in the next header's
//             sender_dropped). The kernel send buffer is kept small so frames wait
//             in our queue, where they can be dropped, rather than in the kernel.
//   lockstep  publish() returns once every connected reader has the whole frame
//             (bounded by `lockstep_timeout`; a timeout is counted).
//
// Faults: stop() closes the listener and every connection (the camera dropping
// off the bus) and start() listens again, as a camera that comes back.
// unplug() closes every connection too but keeps the address bound without
// accepting: a reader that reconnects meanwhile waits in the listen backlog and
// is accepted by plug_in(), so when it gets frames again is decided by the
// server's clock, not by the reader's retry timer (lockstep runs stay identical).

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <span>
#include <vector>

#include "firmware_bridge/camera/frame_codec.hpp"
#include "firmware_bridge/camera/stream_socket.hpp"
#include "firmware_bridge/transport/event_loop.hpp"

namespace firmware_bridge::camera {

enum class DeliveryMode { realtime, lockstep };

struct FrameServerOptions {
  DeliveryMode mode = DeliveryMode::realtime;
  std::size_t queue_frames =
      2;  //!< frames queued per reader in realtime mode (including the one being sent)
  std::chrono::milliseconds lockstep_timeout{2000};  //!< bound on one lockstep publish
  int send_buffer_bytes = 256 * 1024;                //!< kernel send buffer per reader
  std::size_t max_readers = 8;                       //!< further connections are refused (closed)
};

struct FrameServerStats {
  std::uint64_t frames_published = 0;
  std::uint64_t frames_sent = 0;     //!< completely written, summed over readers
  std::uint64_t frames_dropped = 0;  //!< dropped for slow readers (realtime), summed over readers
  std::uint64_t frames_unread = 0;   //!< published while no reader was connected
  std::uint64_t readers_accepted = 0;
  std::uint64_t readers_closed = 0;   //!< readers that went away or failed
  std::uint64_t readers_refused = 0;  //!< beyond max_readers
  std::uint64_t lockstep_timeouts = 0;
};

class FrameServer {
 public:
  //! Listens on `address` (tcp port 0 picks a free port, see address()); throws std::system_error.
  FrameServer(const DeviceUri& address, FrameServerOptions options = {});
  ~FrameServer();
  FrameServer(const FrameServer&) = delete;
  FrameServer& operator=(const FrameServer&) = delete;

  //! Queues a frame for every reader; header.payload_size is set from the payload.
  //! realtime: never blocks. lockstep: returns when all readers have it, false on timeout.
  bool publish(FrameHeader header, std::span<const std::uint8_t> payload);
  //! Accepts readers and writes what the sockets take, without blocking.
  void service();
  //! Waits up to `timeout` for socket readiness, then services.
  void poll(std::chrono::milliseconds timeout);
  //! Registers the listener and readers with `loop` so it services them; detach() before destroying
  //! the loop.
  void attach(transport::EventLoop& loop);
  void detach();

  //! Closes the listener and all readers (disconnect fault).
  void stop();
  //! Listens again on the same address after stop().
  void start();
  bool listening() const { return listener_.valid(); }
  //! Closes every reader and accepts none until plug_in() (the address stays bound).
  void unplug();
  //! Accepts readers again, those waiting since unplug() first.
  void plug_in();
  bool plugged_in() const { return plugged_in_; }

  //! The bound address (with the real port).
  const DeviceUri& address() const { return address_; }
  std::size_t reader_count() const { return readers_.size(); }
  //! Frames waiting (or in progress) for all readers.
  std::size_t queued_frames() const;
  const FrameServerStats& stats() const { return stats_; }

 private:
  struct Pending {
    std::array<std::uint8_t, kFrameHeaderSize> header;
    std::shared_ptr<const std::vector<std::uint8_t>> payload;
    FrameHeader fields;
  };
  struct Reader {
    FileDescriptor fd;
    std::deque<Pending> queue;
    std::size_t offset = 0;  // bytes of queue.front() written
    std::uint32_t dropped = 0;
    bool watching_out = false;
  };

  void accept_readers();
  bool flush(Reader& reader);  // false when the reader is gone
  void close_reader(std::size_t index);
  void update_watch(Reader& reader);
  void drop_closed();

  DeviceUri requested_;
  DeviceUri address_;
  FrameServerOptions options_;
  FileDescriptor listener_;
  std::vector<std::unique_ptr<Reader>> readers_;
  FrameServerStats stats_;
  transport::EventLoop* loop_ = nullptr;
  bool plugged_in_ = true;
};

}  // namespace firmware_bridge::camera
