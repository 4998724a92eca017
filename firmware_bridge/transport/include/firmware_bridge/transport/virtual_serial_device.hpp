#pragma once
// The rig's end of an emulated serial device: a pty pair whose slave end is
// published under a stable symlink (for example RUN/devices/mav1/fc), so the
// autonomy opens it like any tty. The emulated device reads and writes the
// master end through two LineShapers, one per direction, so the link really
// carries baud/10 bytes per second and can lose, corrupt or delay bytes.
//
// The rig keeps a slave descriptor of its own open: without it the master
// reports POLLHUP whenever no driver has the port open, which would spin an
// event loop. A disconnect fault closes the pty (the driver sees a hang-up);
// reconnect() creates a new pty and moves the symlink atomically.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/file_descriptor.hpp"
#include "firmware_bridge/transport/line_shaper.hpp"

namespace firmware_bridge::transport {

struct VirtualSerialConfig {
  std::filesystem::path link_path{};  //!< stable symlink to the slave end; parents are created
  std::uint32_t baud_rate = 230400;   //!< line rate for throttling (8N1)
  bool throttle = true;               //!< limit both directions to baud/10 bytes per second
  std::uint64_t seed = 0;             //!< seeds the fault draws
  //! true: send() already writes what has crossed the line by its time (a bench on
  //! the wall clock). false: the driver sees bytes only at service() (a lockstep
  //! rig's period boundary), so nothing of a period reaches it before the
  //! boundary's other outputs do.
  bool write_on_send = true;
};

enum class LinkDirection {
  to_driver,    //!< bytes the emulated device sends (rig → autonomy)
  from_driver,  //!< bytes the driver sends (autonomy → rig)
};

struct VirtualSerialStats {
  std::uint64_t bytes_to_driver = 0;
  std::uint64_t bytes_from_driver = 0;
  std::uint64_t bytes_unread_dropped =
      0;  //!< left the line while the pty buffer was full (nobody reading)
  std::uint64_t disconnects = 0;
};

class VirtualSerialDevice {
 public:
  using DataCallback = std::function<void(std::span<const std::uint8_t>)>;

  //! Creates the pty and the symlink; throws std::system_error naming the path.
  explicit VirtualSerialDevice(VirtualSerialConfig config);
  ~VirtualSerialDevice();
  VirtualSerialDevice(const VirtualSerialDevice&) = delete;
  VirtualSerialDevice& operator=(const VirtualSerialDevice&) = delete;

  const std::filesystem::path& link_path() const { return config_.link_path; }
  //! The current slave device, e.g. /dev/pts/7 (changes on reconnect).
  const std::string& slave_path() const { return slave_path_; }
  bool connected() const { return master_.valid(); }

  //! The device sends `bytes` at `now` (queued through the to-driver shaper).
  void send(std::span<const std::uint8_t> bytes, ShaperClock::time_point now);
  //! Moves bytes between the pty and the shapers up to `now`; bytes from the
  //! driver that have crossed the line go to the data callback (or receive()).
  void service(ShaperClock::time_point now);
  //! Writes to the pty what the device sent that has crossed the line by
  //! `until`, and nothing else (a lockstep rig answering a request while its
  //! time stands still; the driver's side is left for the next service()).
  void flush_to_driver(ShaperClock::time_point until) { write_master(until); }
  //! Bytes from the driver that have crossed the line, when no callback is set.
  std::size_t receive(std::span<std::uint8_t> out, ShaperClock::time_point now);
  //! As receive(), for a caller whose time stands still (a lockstep rig waiting
  //! for a reply): bytes read now enter the line at `stamp` and are delivered
  //! if they have crossed it by `deliver_until`.
  std::size_t receive(std::span<std::uint8_t> out, ShaperClock::time_point stamp,
                      ShaperClock::time_point deliver_until);
  //! When service() next has work to do, if ever.
  std::optional<ShaperClock::time_point> next_deadline() const;

  void set_faults(LinkDirection direction, const LinkFaults& faults);
  //! Closes the pty: the driver's port hangs up. Queued bytes are lost.
  void disconnect();
  //! Creates a fresh pty and re-points the symlink.
  void reconnect();

  //! Drives the device on wall-clock time from `loop`; `on_data` gets the bytes
  //! from the driver. Detach (or destroy the device) before the loop goes away.
  void attach(EventLoop& loop, DataCallback on_data);
  void detach();

  const VirtualSerialStats& stats() const { return stats_; }
  const LineShaper& shaper(LinkDirection direction) const;

 private:
  void open_pty();
  void publish_link();
  void read_master(ShaperClock::time_point now);
  void write_master(ShaperClock::time_point now);
  void rearm_timer();
  void watch_master();

  VirtualSerialConfig config_;
  FileDescriptor master_;
  FileDescriptor own_slave_;
  std::string slave_path_;
  LineShaper to_driver_;
  LineShaper from_driver_;
  VirtualSerialStats stats_;
  EventLoop* loop_ = nullptr;
  DataCallback on_data_;
  std::optional<EventLoop::TimerId> timer_;
};

}  // namespace firmware_bridge::transport
