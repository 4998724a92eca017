#include "autonomy/app/autonomy_config.hpp"

#include <cctype>
#include <stdexcept>

#include "firmware_bridge/transport/uri.hpp"

namespace autonomy::app {

using firmware_bridge::params::ParameterNode;

AutonomyConfig AutonomyConfig::load(const std::filesystem::path& file) {
  const auto root = ParameterNode::load_file(file);
  AutonomyConfig c;
  if (root.has("vehicle")) c.vehicle = root.text("vehicle");
  if (root.has("models")) c.models_dir = root.text("models");
  const auto fc = root.child("flight_controller");
  c.fc_device = fc.text("device");
  if (fc.has("baud")) c.fc_baud = static_cast<std::uint32_t>(fc.integer("baud", 9600, 1000000));
  c.app_id = static_cast<std::uint32_t>(fc.integer("app_id", 0, 0xFFFFFFFF));
  c.app_key_hex = fc.text("app_key");
  if (c.app_key_hex.size() != 64) fc.fail("app_key", "64 hexadecimal digits");
  for (char ch : c.app_key_hex) {
    if (!std::isxdigit(static_cast<unsigned char>(ch))) fc.fail("app_key", "64 hexadecimal digits");
  }
  if (root.has("foot_switches")) c.foot_switch_device = root.child("foot_switches").text("device");
  const auto field = root.child("field");
  c.field_latitude_deg = field.number("latitude_deg", -90, 90);
  c.field_longitude_deg = field.number("longitude_deg", -180, 180);
  c.field_height_m = field.number_or("height_m", 0.0);
  c.field_x_bearing_deg = field.number_or("x_bearing_deg", 90.0);
  c.mission = root.choice("mission", {"landing", "hover_test", "treasure_hunt"});
  if (root.has("mission_seed"))
    c.mission_seed = static_cast<std::uint64_t>(root.integer("mission_seed", 0, 1LL << 62));
  if (root.has("picking_camera")) {
    const auto cam = root.child("picking_camera");
    c.picking_camera = CameraStreamConfig{cam.text("name"), cam.text("uri")};
  }
  if (root.has("downlink")) c.downlink = root.text("downlink");
  if (root.has("corrections")) c.corrections = root.text("corrections");
  if (root.has("payload_node")) c.payload_bus = root.child("payload_node").text("bus");
  if (root.has("cameras")) {
    const auto cams = root.child("cameras");
    if (!cams.is_sequence()) root.fail("cameras", "a list of {name, uri}");
    for (std::size_t i = 0; i < cams.size(); ++i) {
      const auto cam = cams.element(i);
      c.cameras.push_back({cam.text("name"), cam.text("uri")});
    }
  }
  if (root.has("perception"))
    c.perception_synchronous = root.child("perception").boolean("synchronous");
  if (root.has("max_flight_time_s"))
    c.max_flight_time_s = root.number("max_flight_time_s", 1, 7200);
  if (root.has("control_period_s"))
    c.control_period_s = root.number("control_period_s", 0.0025, 1.0);
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw firmware_bridge::params::ParameterError(root.file() + ": " + e.what());
  }
  return c;
}

void AutonomyConfig::validate() const {
  if (fc_device.empty())
    throw std::invalid_argument("flight_controller.device: expected a device path");
  if (models_dir.empty() || !std::filesystem::is_directory(models_dir)) {
    throw std::invalid_argument("models: expected the models/ folder, got '" + models_dir.string() +
                                "'");
  }
  if (mission == "treasure_hunt" && (!payload_bus || !picking_camera))
    throw std::invalid_argument(
        "mission treasure_hunt: needs payload_node (gripper, LIDAR) and picking_camera");
  if (downlink) {
    const auto uri = firmware_bridge::transport::parse_device_uri(*downlink);  // throws UriError
    if (uri.scheme != firmware_bridge::transport::UriScheme::udp) {
      throw std::invalid_argument("downlink: expected udp:HOST:PORT, got '" + *downlink + "'");
    }
  }
  if (payload_bus) {
    firmware_bridge::transport::DeviceUri uri;
    try {
      uri = firmware_bridge::transport::parse_device_uri(*payload_bus);
    } catch (const firmware_bridge::transport::UriError& e) {
      throw std::invalid_argument(std::string("payload_node.bus: ") + e.what());
    }
    if (uri.scheme != firmware_bridge::transport::UriScheme::udp &&
        uri.scheme != firmware_bridge::transport::UriScheme::socketcan) {
      throw std::invalid_argument(
          "payload_node.bus: expected udp:HOST:PORT or socketcan:IFNAME, got '" + *payload_bus +
          "'");
    }
  }
  if (corrections) {
    firmware_bridge::transport::DeviceUri uri;
    try {
      uri = firmware_bridge::transport::parse_device_uri(*corrections);
    } catch (const firmware_bridge::transport::UriError& e) {
      throw std::invalid_argument(std::string("corrections: ") + e.what());
    }
    if (uri.scheme != firmware_bridge::transport::UriScheme::udp || uri.port == 0) {
      throw std::invalid_argument("corrections: expected udp:HOST:PORT to listen on, got '" +
                                  *corrections + "'");
    }
  }
}

}  // namespace autonomy::app
