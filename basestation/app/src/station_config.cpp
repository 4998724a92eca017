#include "basestation/app/station_config.hpp"

#include <stdexcept>

#include "firmware_bridge/transport/uri.hpp"

namespace basestation::app {

using firmware_bridge::params::ParameterNode;

namespace {

firmware_bridge::gnss::Geodetic position(const ParameterNode& n) {
  return {n.number("latitude_deg", -90, 90), n.number("longitude_deg", -180, 180),
          n.number("height_m", -1000, 10000)};
}

}  // namespace

StationConfig StationConfig::load(const std::filesystem::path& file) {
  const auto root = ParameterNode::load_file(file);
  for (const auto& key : root.keys()) {
    if (key != "station" && key != "models" && key != "gnss" && key != "surveyed" &&
        key != "field" && key != "corrections") {
      root.fail(key, "one of the keys station, models, gnss, surveyed, field, corrections");
    }
  }
  StationConfig c;
  if (root.has("station")) c.station = root.text("station");
  if (c.station.empty()) root.fail("station", "a non-empty sender id");
  if (root.has("models")) c.models_dir = root.text("models");
  const auto gnss = root.child("gnss");
  c.gnss_device = gnss.text("device");
  if (gnss.has("baud"))
    c.gnss_baud = static_cast<std::uint32_t>(gnss.integer("baud", 1200, 4'000'000));
  if (gnss.has("messages"))
    c.gnss_messages =
        gnss.choice("messages", {"ubx", "nmea"}) == "nmea" ? GnssMessages::nmea : GnssMessages::ubx;
  c.surveyed = position(root.child("surveyed"));
  const auto field = root.child("field");
  c.field_origin = position(field);
  c.field_x_bearing_deg = field.number_or("x_bearing_deg", 90.0);
  if (c.field_x_bearing_deg < -360 || c.field_x_bearing_deg > 360)
    field.fail("x_bearing_deg", "a bearing within +-360 deg");
  c.corrections = root.text("corrections");
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw firmware_bridge::params::ParameterError(root.file() + ": " + e.what());
  }
  return c;
}

void StationConfig::validate() const {
  if (gnss_device.empty()) throw std::invalid_argument("gnss.device: expected a device path");
  if (models_dir.empty() || !std::filesystem::is_directory(models_dir)) {
    throw std::invalid_argument("models: expected the models/ folder, got '" + models_dir.string() +
                                "'");
  }
  firmware_bridge::transport::DeviceUri uri;
  try {
    uri = firmware_bridge::transport::parse_device_uri(corrections);
  } catch (const firmware_bridge::transport::UriError& e) {
    throw std::invalid_argument(std::string("corrections: ") + e.what());
  }
  if (uri.scheme != firmware_bridge::transport::UriScheme::udp || uri.port == 0) {
    throw std::invalid_argument("corrections: expected udp:HOST:PORT, got '" + corrections + "'");
  }
}

StationParams StationParams::load(const std::filesystem::path& file) {
  const auto root = ParameterNode::load_file(file);
  StationParams p;
  const auto averaging = root.child("averaging");
  p.averaging_window_s = averaging.number("window_s");
  p.min_fixes = static_cast<std::uint32_t>(averaging.integer("min_fixes", 1, 10000));
  const auto broadcast = root.child("broadcast");
  p.broadcast_period_s = broadcast.number("period_s");
  p.status_log_period_s = broadcast.number("status_log_period_s");
  return p;
}

}  // namespace basestation::app
