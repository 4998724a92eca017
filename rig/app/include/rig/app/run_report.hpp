#pragma once
// What a run leaves in its folder for people and programs: result.json (the
// outcome, the figures, every device's counters) and devices.json (where each
// device of each MAV can be opened, written as soon as they are, for an
// external onboard PC). Both are written beside and renamed, so a reader never
// sees half a file and a crash never leaves one. docs/run-folder.md.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "rig/app/ground_station.hpp"
#include "rig/app/scenario_builder.hpp"
#include "rig/faults/fault_schedule.hpp"
#include "rig/scenario/scenario.hpp"
#include "rig/supervisor/child_process.hpp"

namespace rig::app {

//! What result.json holds.
struct RunResult {
  std::string outcome = "timeout";        //!< landed, completed, timeout, crashed, aborted
  bool success = false;                   //!< the scenario's goal was met (exit code 0)
  std::optional<double> t_landed_s{};     //!< landed: on the platform, rotors stopped [s]
  std::optional<double> t_touchdown_s{};  //!< first contact of the feet with the platform [s]
  std::optional<double> t_first_detection_s{};
  std::optional<double> touchdown_offset_m{};
  double max_tilt_deg = 0;
  std::int64_t missed_deadlines = 0;
  double sim_time_s = 0;
  double wall_time_s = 0;
  std::string detail{};  //!< a sentence a person can read
};

//! A MAV as the report sees it: its devices, what the ground knows, how its autonomy ended.
struct MavReport {
  const Mav& mav;
  const MissionReport& mission;
  std::optional<supervisor::ExitStatus> exit{};  //!< none: still running or never started
};

//! result.json's "vehicles" entry for one MAV: mission, exit, FC, payload and camera counters.
nlohmann::json vehicle_json(const MavReport& m);
//! result.json without the parts owned elsewhere (recording, faults, radio), which the
//! caller adds.
nlohmann::json result_json(const scenario::Scenario& scenario, const RunResult& r,
                           const std::vector<MavReport>& mavs);
//! devices.json: each MAV's links, its app id, its cameras and payload bus.
nlohmann::json device_map_json(const scenario::Scenario& scenario,
                               const std::vector<MavReport>& mavs);

//! result.json's "fault_events": each fault's begin and end as it happened.
nlohmann::json fault_events_json(const std::vector<faults::FaultEvent>& history);
//! The progress line of a run at `t_s` after `wall_s` of wall time: speed, and each
//! MAV's mission state and position.
std::string progress_line(double t_s, double wall_s, const std::vector<MavReport>& mavs);

//! Writes `j` to `file` through a temporary beside it and a rename.
void write_json_atomically(const std::filesystem::path& file, const nlohmann::json& j);

}  // namespace rig::app
