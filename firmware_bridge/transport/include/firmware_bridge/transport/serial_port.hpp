#pragma once
// A serial port opened by path: a USB-UART on the aircraft or bench, or the
// slave end of one of the rig's pty pairs in CI. Raw 8N1, non-blocking.
//
// Hang-up handling: when the far end goes away (POLLHUP, EIO, or EOF: a USB
// adapter unplugged, the rig restarted) the port closes itself, counts the
// hang-up, and — when attached to an EventLoop — retries opening the same path
// every `reopen_interval` until the device is back. The owning process never
// has to restart.

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/file_descriptor.hpp"

namespace firmware_bridge::transport {

struct SerialPortConfig {
  std::string path{};                //!< device path, e.g. /dev/ttyUSB0 or a rig symlink
  std::uint32_t baud_rate = 230400;  //!< one of the standard termios rates
  std::chrono::milliseconds reopen_interval{200};   //!< retry period after a hang-up
  std::size_t max_pending_write_bytes = 64 * 1024;  //!< beyond this, writes are dropped and counted
};

//! Counters a driver reports in its status.
struct SerialPortStats {
  std::uint64_t bytes_read = 0;
  std::uint64_t bytes_written = 0;
  std::uint64_t partial_writes = 0;  //!< writes the kernel took only part of
  std::uint64_t bytes_dropped = 0;   //!< writes refused because the pending buffer was full
  std::uint64_t hangups = 0;         //!< times the far end went away
  std::uint64_t reopens = 0;         //!< successful reopens after a hang-up
  std::uint64_t failed_reopens = 0;  //!< reopen attempts while the device was absent
};

//! Maps a baud rate to its termios speed constant; nullopt if not a standard rate.
std::optional<unsigned> termios_speed(std::uint32_t baud_rate);

//! Puts an open tty into raw 8N1 at `baud_rate` with non-blocking reads; throws on failure.
void configure_raw_8n1(int fd, std::uint32_t baud_rate, const std::string& name);

class SerialPort {
 public:
  //! Called with the bytes just read.
  using DataCallback = std::function<void(std::span<const std::uint8_t>)>;
  //! Called when the port hangs up (false) and when it has reopened (true).
  using StateCallback = std::function<void(bool open)>;

  //! Validates the configuration (throws std::invalid_argument for a non-standard baud rate).
  explicit SerialPort(SerialPortConfig config);
  ~SerialPort();
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  //! Opens the device; throws std::system_error naming the path when it cannot.
  void open();
  //! Tries to open; false (and no throw) when the device is absent.
  bool try_open();
  void close();
  bool is_open() const { return fd_.valid(); }
  int fd() const { return fd_.get(); }

  //! Reads what is available into `buffer`; returns the count (0 when nothing
  //! is there). Detects a hang-up, closes the port and returns 0.
  std::size_t read(std::span<std::uint8_t> buffer);
  //! Queues `bytes` and writes as much as the kernel takes now; the rest goes
  //! out on flush() (called by the event loop on EPOLLOUT when attached).
  //! Returns false when the port is closed or the pending buffer is full (bytes dropped).
  bool write(std::span<const std::uint8_t> bytes);
  //! Writes pending bytes; returns true when none are left.
  bool flush();
  std::size_t pending_write_bytes() const { return pending_.size(); }

  //! Drives the port from `loop`: reads on EPOLLIN and hands the bytes to
  //! `on_data`, flushes on EPOLLOUT, and reopens after hang-ups. The port must
  //! outlive the loop's use of it, or call detach() first.
  void attach(EventLoop& loop, DataCallback on_data, StateCallback on_state = {});
  //! Attached: reads what the tty holds now and hands it to the data callback,
  //! without waiting for the loop to report the fd readable. A read also takes
  //! bytes the kernel has accepted but not yet passed to the line discipline (a
  //! pty's flip buffer, moved by a kernel worker), which readiness can miss: a
  //! reader that must see everything written before some other event (lockstep)
  //! calls this after that event.
  void drain();
  void detach();

  const SerialPortConfig& config() const { return config_; }
  const SerialPortStats& stats() const { return stats_; }

 private:
  void hang_up();
  void watch();
  void schedule_reopen();
  void on_events(std::uint32_t events);
  void update_write_interest();

  SerialPortConfig config_;
  FileDescriptor fd_;
  std::deque<std::uint8_t> pending_;
  SerialPortStats stats_;
  EventLoop* loop_ = nullptr;
  DataCallback on_data_;
  StateCallback on_state_;
  std::optional<EventLoop::TimerId> reopen_timer_;
  bool want_write_events_ = false;
};

}  // namespace firmware_bridge::transport
