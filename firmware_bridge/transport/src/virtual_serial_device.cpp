#include "firmware_bridge/transport/virtual_serial_device.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/epoll.h>
#include <unistd.h>

#include <array>
#include <cerrno>

#include "firmware_bridge/transport/serial_port.hpp"

namespace firmware_bridge::transport {
namespace {
// The event loop services a throttled line at most this often; bytes still
// leave at their exact line times, only in batches.
constexpr auto kMinServicePeriod = std::chrono::milliseconds(1);
}  // namespace

VirtualSerialDevice::VirtualSerialDevice(VirtualSerialConfig config)
    : config_(std::move(config)),
      to_driver_(config_.throttle ? config_.baud_rate : 0, config_.seed),
      from_driver_(config_.throttle ? config_.baud_rate : 0, config_.seed ^ 0x9e3779b97f4a7c15ULL) {
  if (config_.link_path.empty())
    throw std::invalid_argument("virtual serial device: empty link path");
  open_pty();
  publish_link();
}

VirtualSerialDevice::~VirtualSerialDevice() {
  detach();
  // Remove the symlink only if it is still ours (a newer rig may have replaced it).
  std::error_code ec;
  if (std::filesystem::read_symlink(config_.link_path, ec) == slave_path_) {
    std::filesystem::remove(config_.link_path, ec);
  }
}

void VirtualSerialDevice::open_pty() {
  FileDescriptor master(::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!master) throw errno_error("posix_openpt");
  if (::grantpt(master.get()) < 0 || ::unlockpt(master.get()) < 0)
    throw errno_error("grantpt/unlockpt");
  std::array<char, 128> name{};
  if (::ptsname_r(master.get(), name.data(), name.size()) != 0) throw errno_error("ptsname_r");
  FileDescriptor slave(::open(name.data(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!slave) throw errno_error(std::string("open ") + name.data());
  // Raw mode on the line discipline: no echo, no CR/LF mangling, 8 bits clean.
  configure_raw_8n1(slave.get(), config_.baud_rate, name.data());
  master_ = std::move(master);
  own_slave_ = std::move(slave);
  slave_path_ = name.data();
}

void VirtualSerialDevice::publish_link() {
  const auto& link = config_.link_path;
  if (link.has_parent_path()) std::filesystem::create_directories(link.parent_path());
  // Create beside it and rename over it, so a driver never sees a missing link.
  const auto temporary = link.string() + ".new." + std::to_string(::getpid());
  std::error_code ec;
  std::filesystem::remove(temporary, ec);
  std::filesystem::create_symlink(slave_path_, temporary);
  std::filesystem::rename(temporary, link);
}

void VirtualSerialDevice::send(std::span<const std::uint8_t> bytes, ShaperClock::time_point now) {
  if (!master_) return;  // a disconnected line carries nothing
  to_driver_.push(bytes, now);
  if (config_.write_on_send) write_master(now);
  rearm_timer();
}

void VirtualSerialDevice::read_master(ShaperClock::time_point now) {
  std::array<std::uint8_t, 4096> buffer{};
  while (master_) {
    const ssize_t n = ::read(master_.get(), buffer.data(), buffer.size());
    if (n <= 0) break;  // EAGAIN; EIO cannot happen while we hold a slave open
    stats_.bytes_from_driver += static_cast<std::uint64_t>(n);
    from_driver_.push(std::span<const std::uint8_t>(buffer.data(), static_cast<std::size_t>(n)),
                      now);
  }
}

void VirtualSerialDevice::write_master(ShaperClock::time_point now) {
  std::array<std::uint8_t, 4096> buffer{};
  for (;;) {
    const std::size_t n = to_driver_.pop(now, buffer);
    if (n == 0 || !master_) return;
    const ssize_t written = ::write(master_.get(), buffer.data(), n);
    const std::size_t ok = written > 0 ? static_cast<std::size_t>(written) : 0;
    stats_.bytes_to_driver += ok;
    // A real UART transmits whether or not anybody listens: what the pty cannot
    // take has left the line unheard.
    stats_.bytes_unread_dropped += n - ok;
  }
}

void VirtualSerialDevice::service(ShaperClock::time_point now) {
  read_master(now);
  write_master(now);
  if (on_data_) {
    std::array<std::uint8_t, 4096> buffer{};
    for (;;) {
      const std::size_t n = from_driver_.pop(now, buffer);
      if (n == 0) break;
      on_data_(std::span<const std::uint8_t>(buffer.data(), n));
    }
  }
}

std::size_t VirtualSerialDevice::receive(std::span<std::uint8_t> out, ShaperClock::time_point now) {
  return receive(out, now, now);
}

std::size_t VirtualSerialDevice::receive(std::span<std::uint8_t> out, ShaperClock::time_point stamp,
                                         ShaperClock::time_point deliver_until) {
  read_master(stamp);
  return from_driver_.pop(deliver_until, out);
}

std::optional<ShaperClock::time_point> VirtualSerialDevice::next_deadline() const {
  const auto a = to_driver_.next_departure();
  const auto b = from_driver_.next_departure();
  if (a && b) return std::min(*a, *b);
  return a ? a : b;
}

void VirtualSerialDevice::set_faults(LinkDirection direction, const LinkFaults& faults) {
  (direction == LinkDirection::to_driver ? to_driver_ : from_driver_).set_faults(faults);
}

const LineShaper& VirtualSerialDevice::shaper(LinkDirection direction) const {
  return direction == LinkDirection::to_driver ? to_driver_ : from_driver_;
}

void VirtualSerialDevice::disconnect() {
  if (!master_) return;
  if (loop_) loop_->remove_fd(master_.get());
  master_.reset();
  own_slave_.reset();
  to_driver_.clear();
  from_driver_.clear();
  ++stats_.disconnects;
}

void VirtualSerialDevice::reconnect() {
  if (master_) return;
  open_pty();
  publish_link();
  if (loop_) watch_master();
}

void VirtualSerialDevice::watch_master() {
  loop_->add_fd(master_.get(), EPOLLIN, [this](std::uint32_t) {
    service(ShaperClock::now());
    rearm_timer();
  });
}

void VirtualSerialDevice::attach(EventLoop& loop, DataCallback on_data) {
  detach();
  loop_ = &loop;
  on_data_ = std::move(on_data);
  if (master_) watch_master();
}

void VirtualSerialDevice::detach() {
  if (!loop_) return;
  if (master_) loop_->remove_fd(master_.get());
  if (timer_) loop_->cancel_timer(*timer_);
  timer_.reset();
  loop_ = nullptr;
  on_data_ = nullptr;
}

void VirtualSerialDevice::rearm_timer() {
  if (!loop_) return;
  if (timer_) loop_->cancel_timer(*timer_);
  timer_.reset();
  const auto deadline = next_deadline();
  if (!deadline) return;
  const auto delay =
      std::max<ShaperClock::duration>(*deadline - ShaperClock::now(), kMinServicePeriod);
  timer_ = loop_->add_timer(delay, [this] {
    timer_.reset();
    service(ShaperClock::now());
    rearm_timer();
  });
}

}  // namespace firmware_bridge::transport
