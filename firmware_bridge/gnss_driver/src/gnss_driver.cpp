#include "firmware_bridge/gnss_driver/gnss_driver.hpp"

namespace firmware_bridge::gnss_driver {

namespace gnss = firmware_bridge::gnss;
namespace transport = firmware_bridge::transport;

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
      port_({.path = config_.port_path, .baud_rate = config_.baud_rate}) {}

GnssDriver::~GnssDriver() {
  detach();
}

void GnssDriver::attach(transport::EventLoop& loop) {
  port_.try_open();  // absent now: the port retries on its own once attached
  port_.attach(loop, [this](std::span<const std::uint8_t> b) { on_bytes(b, Clock::now()); });
}

void GnssDriver::detach() {
  port_.detach();
}

void GnssDriver::on_bytes(std::span<const std::uint8_t> bytes, Clock::time_point now) {
  scratch_.clear();
  decoder_.feed(bytes, scratch_);
  for (const auto& f : scratch_) {
    const bool wanted = f.source == gnss::FixSource::kNmea ? config_.use_nmea : config_.use_ubx;
    if (!wanted) continue;
    last_fix_ = f;
    last_fix_time_ = now;
    if (on_fix_) on_fix_(f);
  }
}

bool GnssDriver::receiving(Clock::time_point now) const {
  return last_fix_time_ &&
         now - *last_fix_time_ <= std::chrono::duration<double>(config_.no_data_timeout_s);
}

}  // namespace firmware_bridge::gnss_driver
