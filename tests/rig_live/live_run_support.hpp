#pragma once
// What the tests of `rig run --live` with real processes share: run folders,
// the URL of RUN/live.json, the JSON summary a Node.js client prints.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "rig/supervisor/child_process.hpp"

namespace rig::live::testing {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig-live-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

//! `rig run SCENARIO --out OUT` without pictures, cameras at quarter resolution, then `extra`.
inline std::vector<std::string> quick_run_argv(const fs::path& rig, const fs::path& scenario,
                                               const fs::path& out,
                                               const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {rig.string(),    "run", scenario.string(), "--out", out.string(),
                                   "--plot-script", "",    "--camera-scale",  "0.25"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// The URL in RUN/live.json once the rig wrote it (renamed into place, so whole).
inline std::optional<std::string> wait_for_url(const fs::path& run,
                                               rig::supervisor::ChildProcess& rig) {
  for (auto until = std::chrono::steady_clock::now() + 20s;
       std::chrono::steady_clock::now() < until; std::this_thread::sleep_for(20ms)) {
    if (fs::exists(run / "live.json")) return json::parse(read_text(run / "live.json"))["url"];
    if (!rig.running()) return std::nullopt;
  }
  return std::nullopt;
}

// The client's summary: the last line of its output that is a JSON object.
inline json client_summary(const fs::path& log) {
  std::istringstream lines(read_text(log));
  json last = json::object();
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.front() == '{') last = json::parse(line, nullptr, false);
  }
  return last;
}

}  // namespace rig::live::testing
