#include "basestation/app/station_app.hpp"

#include <cmath>
#include <cstdio>

#include "firmware_bridge/transport/uri.hpp"

namespace basestation::app {

namespace gnss = firmware_bridge::gnss;
namespace telemetry = firmware_bridge::telemetry;
namespace transport = firmware_bridge::transport;
using firmware_bridge::params::ParameterNode;
using namespace std::chrono_literals;

std::atomic<bool> StationApp::stop_requested_{false};

namespace {

firmware_bridge::gnss_driver::GnssDriverConfig driver_config(const StationConfig& c) {
  auto d = firmware_bridge::gnss_driver::GnssDriverConfig::load(
      ParameterNode::load_file(c.models_dir / "devices/gnss_receiver.yaml"), c.gnss_device);
  d.baud_rate = c.gnss_baud;
  d.use_ubx = c.gnss_messages == GnssMessages::ubx;
  d.use_nmea = c.gnss_messages == GnssMessages::nmea;
  return d;
}

transport::UdpAddress destination_of(const std::string& uri_text) {
  const auto uri = transport::parse_device_uri(uri_text);
  return {uri.host, uri.port};
}

}  // namespace

StationApp::StationApp(StationConfig config)
    : config_(std::move(config)),
      params_(StationParams::load(config_.models_dir / "basestation/station.yaml")),
      driver_(driver_config(config_), [this](const gnss::GnssFix& f) { on_fix(f); }),
      averager_(config_.surveyed, params_.averaging_window_s, params_.min_fixes),
      destination_(destination_of(config_.corrections)) {}

StationApp::~StationApp() {
  driver_.detach();
}

void StationApp::log(const std::string& line) const {
  std::fprintf(stderr, "[basestation %s] %s\n", config_.station.c_str(), line.c_str());
}

void StationApp::on_fix(const gnss::GnssFix& fix) {
  if (!averager_.add(fix)) return;
  const auto status = averager_.status();
  if (status != last_status_) {
    log(std::string("status ") + std::string(telemetry::to_string(last_status_)) + " -> " +
        std::string(telemetry::to_string(status)));
    last_status_ = status;
  }
  const auto period_ns = std::llround(params_.broadcast_period_s * 1e9);
  const std::int64_t period = fix.utc_time_ns / period_ns;
  if (last_period_ && period <= *last_period_) return;
  last_period_ = period;
  broadcast();
}

telemetry::GnssCorrectionMessage StationApp::message() const {
  telemetry::GnssCorrectionMessage m;
  m.station = config_.station;
  m.seq = seq_;
  m.t_utc_s = averager_.newest_utc_ns().value_or(0) * 1e-9;
  m.status = averager_.status();
  m.field = {config_.field_origin.latitude_deg, config_.field_origin.longitude_deg,
             config_.field_origin.height_m, config_.field_x_bearing_deg};
  m.surveyed = {config_.surveyed.latitude_deg, config_.surveyed.longitude_deg,
                config_.surveyed.height_m};
  if (const auto o = averager_.offset_ned_m()) m.offset_ned_m = std::array{o->x(), o->y(), o->z()};
  m.fixes = averager_.fixes();
  m.window_s = params_.averaging_window_s;
  return m;
}

void StationApp::broadcast() {
  const std::string datagram = telemetry::encode(message());
  ++seq_;
  if (socket_.send_to(
          destination_,
          std::span(reinterpret_cast<const std::uint8_t*>(datagram.data()), datagram.size()))) {
    ++counters_.broadcasts;
  } else {
    ++counters_.send_failures;
  }
}

void StationApp::check_receiver() {
  const bool now = driver_.receiving(transport::Clock::now());
  if (now != receiving_) {
    log(now ? "receiving the GNSS receiver at " + config_.gnss_device
            : "GNSS receiver silent: no broadcast until it speaks again");
    receiving_ = now;
  }
}

std::string StationApp::summary() const {
  const auto& d = driver_.counters();
  const auto& a = averager_.counters();
  char line[320];
  std::snprintf(line, sizeof line,
                "%s: %llu broadcasts (%llu refused), %llu fixes used, %llu without position, "
                "%llu skipped; receiver: %llu bytes, %llu bad, %llu stray",
                std::string(telemetry::to_string(averager_.status())).c_str(),
                static_cast<unsigned long long>(counters_.broadcasts),
                static_cast<unsigned long long>(counters_.send_failures),
                static_cast<unsigned long long>(a.fixes_used),
                static_cast<unsigned long long>(a.no_fix),
                static_cast<unsigned long long>(a.skipped_no_time + a.skipped_old),
                static_cast<unsigned long long>(d.bytes), static_cast<unsigned long long>(d.bad()),
                static_cast<unsigned long long>(d.stray_bytes));
  return line;
}

int StationApp::run() {
  log("surveyed at " + std::to_string(config_.surveyed.latitude_deg) + ", " +
      std::to_string(config_.surveyed.longitude_deg) + "; broadcasting to " +
      destination_.to_string());
  driver_.attach(loop_);
  loop_.add_periodic_timer(200ms, [this] { check_receiver(); });
  if (config_.verbose) {
    loop_.add_periodic_timer(
        std::chrono::milliseconds(std::llround(params_.status_log_period_s * 1e3)),
        [this] { log(summary()); });
  }
  while (!stop_requested_) loop_.run_once(100ms);
  driver_.detach();
  log("stopping; " + summary());
  return 0;
}

}  // namespace basestation::app
