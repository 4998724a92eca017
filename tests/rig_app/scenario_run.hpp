#pragma once
// One `rig run` of a scenario file as the scenario tests start it (lockstep, half-resolution
// cameras, no pictures), and readers for what it leaves: result.json, the autonomy's log and
// series/trajectories.csv. For tests/rig_app's scenario tests (the field record, the
// treasure hunt's faults).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "rig/supervisor/child_process.hpp"

namespace hilrig_test {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

inline const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
inline const fs::path kBinary = HILRIG_TEST_BINARY_DIR;

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Row {
  double t_s = 0, x = 0, y = 0, z = 0;
};

// Every row of series/trajectories.csv for `body` (t, body, ..., x, y, z at columns 3-5).
inline std::vector<Row> rows_of(const fs::path& csv, const std::string& body) {
  std::ifstream in(csv);
  std::vector<Row> out;
  for (std::string line; std::getline(in, line);) {
    if (line.find("," + body + ",") == std::string::npos) continue;
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) f.push_back(cell);
    if (f.size() < 6) continue;
    out.push_back({std::stod(f[0]), std::stod(f[3]), std::stod(f[4]), std::stod(f[5])});
  }
  return out;
}

struct Run {
  fs::path out;
  nlohmann::json result;
  std::string autonomy_log;
};

inline Run run_scenario(const fs::path& scenario, const std::string& name) {
  Run r;
  r.out =
      fs::temp_directory_path() / ("hilrig-scenario-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(r.out);
  rig::supervisor::ChildProcess rig(
      {.name = "rig",
       .argv = {(kBinary / "bin/rig").string(), "run", scenario.string(), "--camera-scale", "0.5",
                "--out", r.out.string(), "--plot-script", ""},
       .log_path = r.out.string() + ".log"});
  const auto status = rig.wait_for(900s);
  EXPECT_TRUE(status) << "rig run did not finish";
  std::ifstream in(r.out / "result.json");
  if (in) r.result = nlohmann::json::parse(in);
  r.autonomy_log = read_text(r.out / "logs/autonomy-mav1.log");
  return r;
}

}  // namespace hilrig_test
