#include "rig/app/run_report.hpp"

#include <cstdio>
#include <fstream>

namespace rig::app {

namespace fs = std::filesystem;

namespace {

nlohmann::json optional_number(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// The payload node's counters, its bus and the gripper's truth.
nlohmann::json payload_json(const MavPayload& p) {
  const auto& c = p.node().counters();
  const auto& bus = p.bus().stats();
  const auto held = p.gripper().held_body();
  return {{"bus", p.host_address()},
          {"status_sent", c.status_sent},
          {"heartbeats_sent", c.heartbeats_sent},
          {"magnet_commands", c.commands},
          {"rejected", c.rejected},
          {"command_timeouts", c.command_timeouts},
          {"dropped_bus_off", c.dropped_bus_off},
          {"bus_frames_sent", bus.frames_sent},
          {"bus_frames_received", bus.frames_received},
          {"bus_send_failures", bus.send_failures},
          {"bus_malformed", bus.malformed},
          {"foreign_frames", p.foreign_frames()},
          {"lidar_samples", p.lidar().samples()},
          {"magnet_on_s", p.magnet_on_s()},
          {"magnet_on_at_end", p.gripper().magnet_on()},
          {"holding_at_end", held.has_value()}};
}

nlohmann::json cameras_json(const MavCameras& cameras) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& cam : cameras.counters()) {
    out[cam.name] = {{"exposures", cam.exposures},
                     {"published", cam.published},
                     {"skipped_late", cam.skipped_late},
                     {"frames_sent", cam.stream.frames_sent},
                     {"frames_dropped", cam.stream.frames_dropped},
                     {"frames_unread", cam.stream.frames_unread},
                     {"lockstep_timeouts", cam.stream.lockstep_timeouts},
                     {"disconnects", cam.disconnects},
                     {"frames_not_exposed_while_gone", cam.frames_not_exposed_while_gone},
                     {"readers_accepted", cam.stream.readers_accepted},
                     {"readers_closed", cam.stream.readers_closed}};
  }
  return out;
}

nlohmann::json camera_streams(const Mav& m) {
  nlohmann::json cams = nlohmann::json::object();
  if (m.devices.cameras) {
    for (const auto& [name, uri] : m.devices.cameras->cameras().streams()) cams[name] = uri;
  }
  return cams;
}

}  // namespace

nlohmann::json vehicle_json(const MavReport& r) {
  const auto& fc = r.mav.devices.fc->emulator();
  const auto& c = fc.counters();
  nlohmann::json v = {{"mission_state", r.mission.state},
                      {"exit", r.exit ? r.exit->describe() : "stopped by the rig"},
                      {"motors_on_at_end", r.mav.body->flight_controller().motors_are_on()},
                      {"fc_requests", c.requests},
                      {"fc_movement_accepted", c.movement_accepted},
                      {"fc_movement_ignored", c.movement_ignored},
                      {"fc_broadcasts", c.broadcasts_sent},
                      {"fc_compass_failsafes", c.compass_failsafes},
                      {"fc_refused_in_failsafe", c.refused_in_failsafe},
                      {"fc_parser_frames", fc.parser_counters().frames},
                      {"fc_parser_rejected_frames", fc.parser_counters().rejected_frames()}};
  if (r.mav.devices.payload) v["payload"] = payload_json(r.mav.devices.payload->payload());
  if (r.mav.devices.cameras) v["cameras"] = cameras_json(r.mav.devices.cameras->cameras());
  return v;
}

nlohmann::json result_json(const scenario::Scenario& scenario, const RunResult& r,
                           const std::vector<MavReport>& mavs) {
  nlohmann::json j = {{"scenario", scenario.name},
                      {"seed", scenario.seed},
                      {"clock", scenario.clock.to_string()},
                      {"outcome", r.outcome},
                      {"detail", r.detail},
                      {"t_landed_s", optional_number(r.t_landed_s)},
                      {"t_touchdown_s", optional_number(r.t_touchdown_s)},
                      {"t_first_detection_s", optional_number(r.t_first_detection_s)},
                      {"touchdown_offset_m", optional_number(r.touchdown_offset_m)},
                      {"max_tilt_deg", r.max_tilt_deg},
                      {"missed_deadlines", r.missed_deadlines},
                      {"sim_time_s", r.sim_time_s},
                      {"wall_time_s", r.wall_time_s}};
  if (!scenario.expected_outcome.empty()) {
    j["expected_outcome"] = scenario.expected_outcome;
    j["as_expected"] = scenario.expected_outcome == r.outcome;
  }
  nlohmann::json vehicles = nlohmann::json::object();
  for (const auto& m : mavs) vehicles[m.mav.setup.id] = vehicle_json(m);
  j["vehicles"] = vehicles;
  return j;
}

nlohmann::json device_map_json(const scenario::Scenario& scenario,
                               const std::vector<MavReport>& mavs) {
  nlohmann::json map = {{"scenario", scenario.name}, {"vehicles", nlohmann::json::array()}};
  for (const auto& r : mavs) {
    const Mav& m = r.mav;
    nlohmann::json v = {
        {"id", m.setup.id},
        {"flight_controller", fs::absolute(m.devices.fc->line().link_path()).string()},
        {"foot_switches", fs::absolute(m.devices.feet->line().link_path()).string()},
        {"baud", m.devices.fc->baud_rate()},
        {"app_id", m.setup.flight_controller.app_id},
        {"cameras", camera_streams(m)}};
    // The payload node's bus, as a host (the bench driver) opens it.
    if (m.devices.payload) v["payload_bus"] = m.devices.payload->payload().host_address();
    map["vehicles"].push_back(v);
  }
  return map;
}

nlohmann::json fault_events_json(const std::vector<faults::FaultEvent>& history) {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : history) {
    events.push_back({{"t_s", e.t_s},
                      {"device", e.device},
                      {"kind", faults::to_string(e.kind)},
                      {"phase", faults::to_string(e.phase)}});
  }
  return events;
}

std::string progress_line(double t_s, double wall_s, const std::vector<MavReport>& mavs) {
  char head[96];
  std::snprintf(head, sizeof head, "[rig] t=%.0f s  %.1fx real time", t_s,
                wall_s > 0 ? t_s / wall_s : 0.0);
  std::string line = head;
  for (const auto& r : mavs) {
    const auto p = r.mav.body->state().p_world_m;
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %s: %s (%.1f, %.1f, %.1f) m", r.mav.setup.id.c_str(),
                  r.mission.state.c_str(), p.x(), p.y(), p.z());
    line += buf;
  }
  return line;
}

void write_json_atomically(const fs::path& file, const nlohmann::json& j) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, file);
}

}  // namespace rig::app
