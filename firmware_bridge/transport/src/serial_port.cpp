#include "firmware_bridge/transport/serial_port.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/epoll.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <stdexcept>
#include <vector>

namespace firmware_bridge::transport {

std::optional<unsigned> termios_speed(std::uint32_t baud_rate) {
  switch (baud_rate) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 500000:
      return B500000;
    case 921600:
      return B921600;
    case 1000000:
      return B1000000;
    default:
      return std::nullopt;
  }
}

void configure_raw_8n1(int fd, std::uint32_t baud_rate, const std::string& name) {
  const auto speed = termios_speed(baud_rate);
  if (!speed)
    throw std::invalid_argument(name + ": unsupported baud rate " + std::to_string(baud_rate));
  termios tio{};
  if (::tcgetattr(fd, &tio) < 0) throw errno_error("tcgetattr " + name);
  ::cfmakeraw(&tio);
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  // VMIN 1 with O_NONBLOCK: an empty line reads as EAGAIN. (VMIN 0 would make
  // it read as 0 bytes, which is indistinguishable from a hang-up.)
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  ::cfsetispeed(&tio, *speed);
  ::cfsetospeed(&tio, *speed);
  if (::tcsetattr(fd, TCSANOW, &tio) < 0) throw errno_error("tcsetattr " + name);
}

SerialPort::SerialPort(SerialPortConfig config) : config_(std::move(config)) {
  if (config_.path.empty()) throw std::invalid_argument("serial port: empty device path");
  if (!termios_speed(config_.baud_rate)) {
    throw std::invalid_argument("serial port " + config_.path + ": unsupported baud rate " +
                                std::to_string(config_.baud_rate) +
                                " (expected a standard rate such as 115200 or 230400)");
  }
}

SerialPort::~SerialPort() {
  detach();
}

bool SerialPort::try_open() {
  const int fd = ::open(config_.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return false;
  FileDescriptor owned(fd);
  configure_raw_8n1(fd, config_.baud_rate, config_.path);
  ::tcflush(fd, TCIOFLUSH);  // stale bytes from before we opened are not ours
  fd_ = std::move(owned);
  return true;
}

void SerialPort::open() {
  if (!try_open()) throw errno_error("open serial port " + config_.path);
}

void SerialPort::close() {
  if (loop_ && fd_) loop_->remove_fd(fd_.get());
  fd_.reset();
  pending_.clear();
}

void SerialPort::hang_up() {
  ++stats_.hangups;
  close();
  if (on_state_) on_state_(false);
  if (loop_) schedule_reopen();
}

std::size_t SerialPort::read(std::span<std::uint8_t> buffer) {
  if (!fd_) return 0;
  const ssize_t n = ::read(fd_.get(), buffer.data(), buffer.size());
  if (n > 0) {
    stats_.bytes_read += static_cast<std::uint64_t>(n);
    return static_cast<std::size_t>(n);
  }
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return 0;
  // EOF or EIO on a tty: the other end is gone (pty master closed, USB unplugged).
  hang_up();
  return 0;
}

bool SerialPort::write(std::span<const std::uint8_t> bytes) {
  if (!fd_) return false;
  if (pending_.size() + bytes.size() > config_.max_pending_write_bytes) {
    stats_.bytes_dropped += bytes.size();
    return false;
  }
  pending_.insert(pending_.end(), bytes.begin(), bytes.end());
  flush();
  return true;
}

bool SerialPort::flush() {
  std::array<std::uint8_t, 4096> chunk{};
  while (fd_ && !pending_.empty()) {
    const std::size_t count = std::min(chunk.size(), pending_.size());
    std::copy_n(pending_.begin(), count, chunk.begin());
    const ssize_t n = ::write(fd_.get(), chunk.data(), count);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) break;
      hang_up();
      return false;
    }
    stats_.bytes_written += static_cast<std::uint64_t>(n);
    pending_.erase(pending_.begin(), pending_.begin() + n);
    if (static_cast<std::size_t>(n) < count) {
      ++stats_.partial_writes;
      break;
    }
  }
  update_write_interest();
  return pending_.empty();
}

void SerialPort::attach(EventLoop& loop, DataCallback on_data, StateCallback on_state) {
  detach();
  loop_ = &loop;
  on_data_ = std::move(on_data);
  on_state_ = std::move(on_state);
  if (fd_) {
    watch();
  } else {
    schedule_reopen();
  }
}

void SerialPort::detach() {
  if (!loop_) return;
  if (fd_) loop_->remove_fd(fd_.get());
  if (reopen_timer_) loop_->cancel_timer(*reopen_timer_);
  reopen_timer_.reset();
  loop_ = nullptr;
}

void SerialPort::watch() {
  want_write_events_ = !pending_.empty();
  loop_->add_fd(fd_.get(), EPOLLIN | (want_write_events_ ? EPOLLOUT : 0u),
                [this](std::uint32_t events) { on_events(events); });
}

void SerialPort::update_write_interest() {
  if (!loop_ || !fd_ || !loop_->watches(fd_.get())) return;
  const bool want = !pending_.empty();
  if (want == want_write_events_) return;
  want_write_events_ = want;
  loop_->modify_fd(fd_.get(), EPOLLIN | (want ? EPOLLOUT : 0u));
}

void SerialPort::drain() {
  if (fd_ && loop_) on_events(EPOLLIN);
}

void SerialPort::on_events(std::uint32_t events) {
  if (events & EPOLLOUT) flush();
  if (events & (EPOLLIN | EPOLLHUP | EPOLLERR)) {
    std::array<std::uint8_t, 4096> buffer{};
    // Drain what is there; a hang-up shows as EIO/EOF on the read after the data.
    while (fd_) {
      const std::size_t n = read(buffer);
      if (n == 0) break;
      if (on_data_) on_data_(std::span<const std::uint8_t>(buffer.data(), n));
    }
    if (fd_ && (events & (EPOLLHUP | EPOLLERR))) hang_up();
  }
}

void SerialPort::schedule_reopen() {
  if (reopen_timer_) return;
  reopen_timer_ = loop_->add_periodic_timer(config_.reopen_interval, [this] {
    if (!try_open()) {
      ++stats_.failed_reopens;
      return;
    }
    loop_->cancel_timer(*reopen_timer_);
    reopen_timer_.reset();
    ++stats_.reopens;
    watch();
    if (on_state_) on_state_(true);
  });
}

}  // namespace firmware_bridge::transport
