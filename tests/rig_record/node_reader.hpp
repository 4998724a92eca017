#pragma once
// The independent reader: @mcap/core under Node.js, installed by scripts/setup
// with `npm ci` from the committed package-lock.json into
// tests/rig_record/mcap_reader/node_modules (never from inside a test). A test
// that needs it fails, naming scripts/setup, when the install is missing or
// older than the lock file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "subprocess.hpp"
#include "test_files.hpp"

namespace rig::record::testing {

inline std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

//! The reader's folder in the sources, with the packages scripts/setup installed
//! there (`npm ci`, from its package-lock.json); fails the test if they are missing.
inline std::filesystem::path install_node_reader() {
  namespace fs = std::filesystem;
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  if (!source) ADD_FAILURE() << "ctest sets HILRIG_SOURCE_DIR";
  const fs::path dir = fs::path(source ? source : ".") / "tests/rig_record/mcap_reader";
  const fs::path stamp = dir / "node_modules" / ".hilrig-installed-lock";
  if (!fs::exists(stamp) || file_text(stamp) != file_text(dir / "package-lock.json")) {
    ADD_FAILURE() << "@mcap/core is not installed in " << dir.string()
                  << " or is older than its package-lock.json: run scripts/setup";
  }
  return dir;
}

//! Runs `node check.mjs args...`; returns its exit code and parsed JSON output.
struct NodeResult {
  int exit_code;
  nlohmann::json json;
};
//! Runs `node script args...` in the reader's folder; its exit code and parsed JSON output.
inline NodeResult run_node_script(const std::filesystem::path& dir, const std::string& script,
                                  const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"node", script};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto r = run(argv, dir);
  NodeResult out{r.exit_code, nlohmann::json::parse(r.output, nullptr, false)};
  if (out.json.is_discarded()) {
    ADD_FAILURE() << "node " << script << " printed no JSON (exit " << r.exit_code << "):\n"
                  << r.output;
    out.json = nlohmann::json::object();
  }
  return out;
}

inline NodeResult run_node_reader(const std::filesystem::path& dir,
                                  const std::vector<std::string>& args) {
  return run_node_script(dir, "check.mjs", args);
}

}  // namespace rig::record::testing
