#pragma once
// Builds fault schedules from YAML text in a scenario with one MAV, for tests.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/faults/fault_injector.hpp"

namespace rig::faults::test {

namespace fs = std::filesystem;

inline fs::path source_dir() {
  const char* s = std::getenv("HILRIG_SOURCE_DIR");
  return s ? fs::path(s) : fs::path(HILRIG_TEST_SOURCE_DIR);
}

inline firmware_bridge::params::ParameterNode load_model(const std::string& relative) {
  return firmware_bridge::params::ParameterNode::load_file(source_dir() / "models" / relative);
}

//! A scenario with vehicle mav1 (realistic sensors) and `faults` (the YAML lines of the list).
inline scenario::Scenario scenario_of(const std::string& faults) {
  static int n = 0;
  const fs::path file =
      fs::temp_directory_path() /
      ("hilrig-fault-effects-" + std::to_string(::getpid()) + "-" + std::to_string(n++) + ".yaml");
  std::ofstream(file) << "name: t\narena: mbzirc2017\nseed: 1\ntime_limit_s: 60\n"
                         "sensors: realistic\nvehicles:\n"
                         "  - {id: mav1, model: matrice100, role: picking, start_p_world_m: [0, 0, "
                         "0], mission: landing, flight_controller: {app_id: 1, app_key: "
                      << std::string(64, 'a') << "}}\n"
                      << (faults.empty() ? "" : "faults:\n" + faults);
  auto s = scenario::Scenario::load(file);
  fs::remove(file);
  return s;
}

//! A schedule from `faults` (the YAML lines of the list) for vehicle mav1.
inline FaultSchedule schedule_of(const std::string& faults) {
  return FaultSchedule::load(scenario_of(faults));
}

inline const std::vector<VehicleHeight>& no_heights() {
  static const std::vector<VehicleHeight> h{{"mav1", 0.0}};
  return h;
}

}  // namespace rig::faults::test
