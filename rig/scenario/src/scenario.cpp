#include "rig/scenario/scenario.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

namespace rig::scenario {

using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;

namespace {

// Names that become file names (models, arenas, folders): no paths, no surprises.
bool is_name(const std::string& s) {
  return !s.empty() &&
         s.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") == std::string::npos;
}

std::string file_name(const ParameterNode& node, const std::string& key, const std::string& what) {
  std::string v = node.text(key);
  if (!is_name(v)) node.fail(key, what + " (lower-case letters, digits, '-' and '_')");
  return v;
}

bool is_hex(const std::string& s) {
  for (char c : s) {
    if (!std::isxdigit(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

Eigen::Vector3d vector3(const ParameterNode& node, const std::string& key) {
  const auto v = node.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

FlightControllerSetup load_flight_controller(const ParameterNode& node) {
  node.expect_keys({"app_id", "app_key", "rc_mode"});
  FlightControllerSetup fc;
  fc.app_id = static_cast<std::uint32_t>(node.integer("app_id", 0, 0xFFFFFFFF));
  fc.app_key_hex = node.text("app_key");
  if (fc.app_key_hex.size() != 64 || !is_hex(fc.app_key_hex)) {
    node.fail("app_key", "64 hexadecimal digits (the 32-byte AES key)");
  }
  const std::string mode = node.has("rc_mode") ? node.choice("rc_mode", {"p", "a", "f"}) : "f";
  fc.rc_mode = mode == "p" ? RcSwitch::p : mode == "a" ? RcSwitch::a : RcSwitch::f;
  return fc;
}

VehicleSetup load_vehicle(const ParameterNode& node) {
  if (!node.is_map()) node.fail("", "a vehicle (a map with id, model, role, ...)");
  node.expect_keys({"id", "model", "role", "start_p_world_m", "start_yaw_rad", "flight_controller",
                    "mission", "start_autonomy", "payload_bus", "description"});
  VehicleSetup v;
  v.id = file_name(node, "id", "a vehicle id that can name a folder");
  v.model = file_name(node, "model", "a model in models/vehicles");
  v.role = node.choice("role", {"landing", "picking"});
  v.start_p_world_m = vector3(node, "start_p_world_m");  // inside the arena: physical_checks.cpp
  v.start_yaw_rad =
      node.has("start_yaw_rad") ? node.number("start_yaw_rad", -2 * M_PI, 2 * M_PI) : 0.0;
  v.flight_controller = load_flight_controller(node.child("flight_controller"));
  v.mission = node.text("mission");
  if (node.has("start_autonomy")) v.start_autonomy = node.boolean("start_autonomy");
  if (node.has("payload_bus")) {
    v.payload_bus = node.text("payload_bus");
    if (v.role != "picking") node.fail("payload_bus", "no payload_bus: only a picking MAV has one");
    if (v.payload_bus.rfind("udp-hub:", 0) != 0 && v.payload_bus.rfind("socketcan:", 0) != 0)
      node.fail("payload_bus", "udp-hub:HOST:PORT or socketcan:IFNAME (the rig's end of the bus)");
  }
  return v;
}

}  // namespace

Scenario Scenario::load(const std::filesystem::path& file) {
  const auto root = ParameterNode::load_file(file);
  if (!root.is_map()) root.fail("", "a scenario (a map with name, arena, vehicles, ...)");
  root.expect_keys({"name",
                    "description",
                    "arena",
                    "seed",
                    "clock",
                    "time_limit_s",
                    "control_period_s",
                    "reply_timeout_s",
                    "late_threshold_s",
                    "disks",
                    "treasure_hunt",
                    "basestation",
                    "radio",
                    "sensors",
                    "landing_vehicle",
                    "judge",
                    "wind",
                    "vehicles",
                    "faults",
                    "expected_outcome"});
  Scenario s;
  s.file = file;
  s.name = file_name(root, "name", "a scenario name that can name a run folder");
  if (root.has("description")) s.description = root.text("description");
  s.arena = file_name(root, "arena", "an arena in models/arenas");
  s.seed = static_cast<std::uint64_t>(root.integer("seed", 0, std::int64_t{1} << 53));
  try {
    s.clock = clock::ClockMode::parse(root.has("clock") ? root.text("clock") : "lockstep");
  } catch (const std::invalid_argument&) {
    root.fail("clock", "lockstep, realtime or scaled:N with N > 0");
  }
  s.time_limit_s = root.number("time_limit_s", 1.0, 86400.0);
  s.control_period_s =
      root.has("control_period_s") ? root.number("control_period_s", 0.001, 1.0) : 0.02;
  s.reply_timeout_s =
      root.has("reply_timeout_s") ? root.number("reply_timeout_s", 0.001, 60.0) : 0.5;
  s.late_threshold_s =
      root.has("late_threshold_s") ? root.number("late_threshold_s", 0.0, 10.0) : 0.025;
  if (root.has("disks")) {
    s.disks = root.text("disks");
    if (s.disks.empty() ||
        s.disks.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") != std::string::npos)
      root.fail("disks", "the name of a disk file in models/arenas (e.g. treasure_hunt_disks)");
  }
  if (root.has("treasure_hunt")) {
    s.treasure_hunt = file_name(root, "treasure_hunt", "a treasure-hunt arena in models/arenas");
    // Both would put two sets of disks in one world.
    if (!s.disks.empty()) root.fail("treasure_hunt", "either disks or treasure_hunt, not both");
  }
  if (root.has("basestation")) s.basestation = root.boolean("basestation");
  if (root.has("expected_outcome"))
    s.expected_outcome = root.choice(
        "expected_outcome", {"landed", "completed", "aborted", "timeout", "time_limit", "crashed"});
  if (root.has("radio")) {
    s.radio = root.child("radio");
    if (!s.radio->is_map())
      root.fail("radio", "a map such as {latency_s: 0.05, loss_probability: 0.01}");
  }
  if (root.has("sensors")) {
    s.sensors = root.choice("sensors", {"ideal", "realistic"}) == "realistic"
                    ? SensorMode::realistic
                    : SensorMode::ideal;
  }

  if (root.has("landing_vehicle")) {
    const auto lv = root.child("landing_vehicle");
    lv.expect_keys({"enabled", "start_s_m"});
    s.landing_vehicle.enabled = lv.boolean("enabled");
    if (lv.has("start_s_m")) s.landing_vehicle.start_s_m = lv.number("start_s_m", 0.0, 1.0e6);
  }
  // Scoring (rig/app/judge.hpp): landing by default where there is a vehicle to land on.
  s.judge = root.has("judge") ? root.choice("judge", {"landing", "survival", "treasure_hunt"})
            : !s.treasure_hunt.empty()  ? "treasure_hunt"
            : s.landing_vehicle.enabled ? "landing"
                                        : "survival";
  if (s.judge == "treasure_hunt" && s.treasure_hunt.empty())
    root.fail("judge", "a treasure_hunt: arena for the treasure_hunt judge");
  if (root.has("wind")) {
    const auto w = root.child("wind");
    w.expect_keys({"steady_world_m_s", "gust_std_m_s", "gust_correlation_time_s"});
    s.wind.steady_world_m_s = vector3(w, "steady_world_m_s");
    if (w.has("gust_std_m_s")) s.wind.gust_std_m_s = w.number("gust_std_m_s", 0.0, 10.0);
    if (w.has("gust_correlation_time_s"))
      s.wind.gust_correlation_time_s = w.number("gust_correlation_time_s", 0.1, 3600.0);
    if (s.wind.steady_world_m_s.norm() > 20.0) w.fail("steady_world_m_s", "a wind below 20 m/s");
  }

  const auto vehicles = root.child("vehicles");
  if (!vehicles.is_sequence() || vehicles.size() == 0)
    root.fail("vehicles", "a non-empty list of vehicles");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const auto node = vehicles.element(i);
    s.vehicles.push_back(load_vehicle(node));
    if (!ids.insert(s.vehicles.back().id).second)
      node.fail("id", "an id not used by another vehicle");
  }

  if (root.has("faults")) {
    const auto faults = root.child("faults");
    if (!faults.is_sequence()) root.fail("faults", "a list of fault entries");
    for (std::size_t i = 0; i < faults.size(); ++i) {
      const auto node = faults.element(i);
      s.faults.push_back({node.text("device"), node.text("kind"), node});
    }
  }
  return s;
}

}  // namespace rig::scenario
