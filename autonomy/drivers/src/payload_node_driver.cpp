#include "autonomy/drivers/payload_node_driver.hpp"

#include <sys/epoll.h>

#include <chrono>

#include "firmware_bridge/payload/can_conversion.hpp"

namespace autonomy::drivers {

namespace pl = firmware_bridge::payload;
namespace transport = firmware_bridge::transport;

PayloadNodeDriverConfig PayloadNodeDriverConfig::load(
    const firmware_bridge::params::ParameterNode& n, std::string bus_address) {
  PayloadNodeDriverConfig c;
  c.bus_address = std::move(bus_address);
  c.ids.base = static_cast<std::uint32_t>(n.integer("can_base_id", 0, 0x7F0));
  c.command_rate_hz = n.number("command_rate_hz", 0.1, 1000.0);
  c.no_data_timeout_s = n.number("no_data_timeout_s", 0.001, 100.0);
  return c;
}

PayloadNodeDriver::PayloadNodeDriver(PayloadNodeDriverConfig config, StatusCallback on_status)
    : config_(std::move(config)),
      on_status_(std::move(on_status)),
      bus_(transport::open_can_bus(config_.bus_address)),
      decoder_(config_.ids) {
  // Only this node's two outgoing messages; the kernel (or the UDP bus) filters the rest.
  bus_->set_filters(
      {{config_.ids.status(), 0x7FF, false}, {config_.ids.heartbeat(), 0x7FF, false}});
}

PayloadNodeDriver::~PayloadNodeDriver() {
  detach();
}

void PayloadNodeDriver::attach(transport::EventLoop& loop) {
  detach();
  loop_ = &loop;
  loop.add_fd(bus_->fd(), EPOLLIN, [this](std::uint32_t) { poll(Clock::now()); });
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / config_.command_rate_hz));
  timer_ = loop.add_periodic_timer(period, [this] {
    if (commanding_) send_command();
  });
}

void PayloadNodeDriver::detach() {
  if (!loop_) return;
  loop_->remove_fd(bus_->fd());
  if (timer_) loop_->cancel_timer(*timer_);
  timer_.reset();
  loop_ = nullptr;
}

void PayloadNodeDriver::set_magnet(bool on) {
  magnet_on_ = on;
  if (commanding_) send_command();
}

void PayloadNodeDriver::send_command() {
  bus_->send(
      pl::to_can_frame(pl::encode_magnet_command(config_.ids, {command_sequence_++, magnet_on_})));
}

void PayloadNodeDriver::poll(Clock::time_point now) {
  // Bounded per call so a flooded bus cannot starve the loop.
  for (int i = 0; i < 256; ++i) {
    const auto frame = bus_->receive();
    if (!frame) break;
    const auto pf = pl::from_can_frame(*frame);
    if (!pf) continue;
    const auto msg = decoder_.push(*pf);
    if (!msg) continue;
    if (const auto* s = std::get_if<pl::Status>(&*msg)) {
      status_ = *s;
      last_status_time_ = now;
      if (on_status_) on_status_(*s);
    } else if (const auto* h = std::get_if<pl::Heartbeat>(&*msg)) {
      heartbeat_ = *h;
    }
  }
}

bool PayloadNodeDriver::receiving(Clock::time_point now) const {
  return last_status_time_ &&
         now - *last_status_time_ <= std::chrono::duration<double>(config_.no_data_timeout_s);
}

}  // namespace autonomy::drivers
