#include "autonomy/drivers/foot_switch_driver.hpp"

#include <bit>

namespace autonomy::drivers {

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
      reader_({.path = config_.port_path, .baud_rate = config_.baud_rate},
              config_.no_data_timeout_s, [this](auto bytes) { return decode(bytes); }) {}

FootSwitchDriver::~FootSwitchDriver() {
  detach();
}

std::size_t FootSwitchDriver::decode(std::span<const std::uint8_t> bytes) {
  std::size_t frames = 0;
  for (const auto b : bytes) {
    if (const auto r = decoder_.push(b)) {
      switches_ = r->switches;
      ++frames;
      if (on_report_) on_report_(*r);
    }
  }
  return frames;
}

int FootSwitchDriver::closed_count() const {
  return switches_ ? std::popcount(*switches_) : 0;
}

}  // namespace autonomy::drivers
