#include "firmware_bridge/gnss_driver/gnss_driver.hpp"

namespace firmware_bridge::gnss_driver {

namespace gnss = firmware_bridge::gnss;

GnssDriverConfig GnssDriverConfig::load(const firmware_bridge::params::ParameterNode& n,
                                        std::string port_path) {
  GnssDriverConfig c;
  c.port_path = std::move(port_path);
  c.baud_rate = static_cast<std::uint32_t>(n.integer("baud_rate", 1200, 4'000'000));
  c.no_data_timeout_s = n.number("no_data_timeout_s", 0.01, 3600.0);
  return c;
}

GnssDriver::GnssDriver(GnssDriverConfig config, FixCallback on_fix)
    : config_(std::move(config)),
      on_fix_(std::move(on_fix)),
      reader_({.path = config_.port_path, .baud_rate = config_.baud_rate},
              config_.no_data_timeout_s, [this](auto bytes) { return decode(bytes); }) {}

GnssDriver::~GnssDriver() {
  detach();
}

std::size_t GnssDriver::decode(std::span<const std::uint8_t> bytes) {
  scratch_.clear();
  decoder_.feed(bytes, scratch_);
  std::size_t fixes = 0;
  for (const auto& f : scratch_) {
    const bool wanted = f.source == gnss::FixSource::kNmea ? config_.use_nmea : config_.use_ubx;
    if (!wanted) continue;
    last_fix_ = f;
    ++fixes;
    if (on_fix_) on_fix_(f);
  }
  return fixes;
}

}  // namespace firmware_bridge::gnss_driver
