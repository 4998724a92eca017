#include "autonomy/drivers/foot_switch_driver.hpp"

#include <bit>

namespace autonomy::drivers {

namespace transport = firmware_bridge::transport;

FootSwitchDriverConfig FootSwitchDriverConfig::load(const firmware_bridge::params::ParameterNode& n,
                                                    std::string port_path) {
  FootSwitchDriverConfig c;
  c.port_path = std::move(port_path);
  c.baud_rate = static_cast<std::uint32_t>(n.integer("baud_rate", 1200, 4'000'000));
  c.no_data_timeout_s = n.number("no_data_timeout_s", 0.001, 3600.0);
  return c;
}

FootSwitchDriver::FootSwitchDriver(FootSwitchDriverConfig config, ReportCallback on_report)
    : config_(std::move(config)),
      on_report_(std::move(on_report)),
      port_({.path = config_.port_path, .baud_rate = config_.baud_rate}) {}

FootSwitchDriver::~FootSwitchDriver() {
  detach();
}

void FootSwitchDriver::attach(transport::EventLoop& loop) {
  port_.try_open();
  port_.attach(loop, [this](std::span<const std::uint8_t> b) { on_bytes(b, Clock::now()); });
}

void FootSwitchDriver::detach() {
  port_.detach();
}

void FootSwitchDriver::on_bytes(std::span<const std::uint8_t> bytes, Clock::time_point now) {
  for (const auto b : bytes) {
    if (const auto r = decoder_.push(b)) {
      switches_ = r->switches;
      last_frame_time_ = now;
      if (on_report_) on_report_(*r);
    }
  }
}

bool FootSwitchDriver::receiving(Clock::time_point now) const {
  return last_frame_time_ &&
         now - *last_frame_time_ <= std::chrono::duration<double>(config_.no_data_timeout_s);
}

int FootSwitchDriver::closed_count() const {
  return switches_ ? std::popcount(*switches_) : 0;
}

}  // namespace autonomy::drivers
