#include "rig/app/run_folder.hpp"

#include <fstream>
#include <vector>

namespace rig::app {

namespace fs = std::filesystem;

namespace {

// "udp:127.0.0.1:PORT" -> PORT; 0 for anything else (socketcan:, a host name).
std::uint16_t loopback_udp_port(const std::string& address) {
  const std::string prefix = "udp:127.0.0.1:";
  if (address.rfind(prefix, 0) != 0) return 0;
  try {
    const long port = std::stol(address.substr(prefix.size()));
    return port > 0 && port < 65536 ? static_cast<std::uint16_t>(port) : 0;
  } catch (const std::exception&) {
    return 0;
  }
}

// The files of a run besides result.json and run.mcap (docs/run-folder.md).
bool written_by_a_run(const fs::path& entry) {
  const std::string name = entry.filename().string();
  const auto ends_with = [&](const std::string& tail) {
    return name.size() >= tail.size() &&
           name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return name == "result.json" || name == "run.mcap" || name == "series" || name == "logs" ||
         name == "devices" || name == "devices.json" || name == "live.json" ||
         name == "basestation.yaml" || name == "top_view.png" ||
         (name.rfind("height_", 0) == 0 && ends_with(".png")) || ends_with("-autonomy.yaml");
}

}  // namespace

bool holds_a_run(const fs::path& out) {
  std::error_code ec;
  return fs::exists(out / "result.json", ec) || fs::exists(out / "run.mcap", ec);
}

std::optional<std::string> refuse_reuse(const fs::path& out, bool force) {
  if (force || !holds_a_run(out)) return std::nullopt;
  return "run folder '" + out.string() +
         "' already holds a run (result.json or run.mcap); choose another --out, or pass "
         "--force to replace it";
}

void clear_previous_run(const fs::path& out) {
  std::error_code ec;
  if (!fs::is_directory(out, ec)) return;
  std::vector<fs::path> doomed;  // collected first: removing while iterating is unspecified
  for (const auto& entry : fs::directory_iterator(out)) {
    if (written_by_a_run(entry.path())) doomed.push_back(entry.path());
  }
  for (const auto& path : doomed) fs::remove_all(path);
}

std::map<std::string, std::uint16_t> udp_ports_of_device_map(const nlohmann::json& map) {
  std::map<std::string, std::uint16_t> ports;
  if (!map.is_object() || !map.contains("vehicles") || !map["vehicles"].is_array()) return ports;
  const auto& vehicles = map["vehicles"];
  for (const auto& v : vehicles) {
    if (!v.is_object() || !v.contains("id") || !v["id"].is_string()) continue;
    const std::string id = v["id"];
    if (v.contains("payload_bus") && v["payload_bus"].is_string()) {
      if (const auto port = loopback_udp_port(v["payload_bus"])) ports[id + "/payload_bus"] = port;
    }
  }
  // The map's one downlink is the first vehicle's (RunSession::write_device_map).
  if (!vehicles.empty() && vehicles[0].is_object() && vehicles[0].contains("id") &&
      vehicles[0]["id"].is_string() && map.contains("downlink") && map["downlink"].is_string()) {
    if (const auto port = loopback_udp_port(map["downlink"]))
      ports[vehicles[0]["id"].get<std::string>() + "/downlink"] = port;
  }
  return ports;
}

std::map<std::string, std::uint16_t> keep_serve_session(const fs::path& out) {
  std::map<std::string, std::uint16_t> ports;
  std::ifstream in(out / "devices.json");
  if (in) {
    // An unreadable map (the earlier session died writing it) costs only the ports.
    const auto map = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (!map.is_discarded()) ports = udp_ports_of_device_map(map);
  }
  // A driver waiting for devices.json must see the new session's, never the old one.
  if (!holds_a_run(out) && !fs::exists(out / "devices.json")) return ports;
  const fs::path previous = out / "previous";
  fs::remove_all(previous);
  fs::create_directories(previous);
  for (const std::string name :
       {"result.json", "run.mcap", "series", "logs", "devices.json", "live.json"}) {
    std::error_code ec;
    if (fs::exists(out / name, ec)) fs::rename(out / name, previous / name);
  }
  return ports;
}

}  // namespace rig::app
