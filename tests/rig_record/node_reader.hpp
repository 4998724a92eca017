#pragma once
// The independent reader: @mcap/core under Node.js, installed with `npm ci`
// from the committed package-lock.json into build/tests/rig_record_mcap_reader/.
// The install is redone whenever the lock file changes; if npm cannot reach
// the registry the install fails and so does every test that needs it.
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

//! Installs the reader once (under a file lock, as ctest may run tests in
//! parallel) and returns its folder; fails the test if npm fails.
inline std::filesystem::path install_node_reader() {
  namespace fs = std::filesystem;
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  if (!source) ADD_FAILURE() << "ctest sets HILRIG_SOURCE_DIR";
  const fs::path from = fs::path(source ? source : ".") / "tests/rig_record/mcap_reader";
  const fs::path dir = test_program_dir() / "rig_record_mcap_reader";
  fs::create_directories(dir);
  const int lock = ::open((dir / ".lock").c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
  ::flock(lock, LOCK_EX);
  for (const char* name : {"package.json", "package-lock.json", "check.mjs"}) {
    fs::copy_file(from / name, dir / name, fs::copy_options::overwrite_existing);
  }
  const fs::path stamp = dir / "node_modules" / ".hilrig-installed-lock";
  if (!fs::exists(stamp) || file_text(stamp) != file_text(dir / "package-lock.json")) {
    const auto npm = run({"sh", "-c",
                          "npm ci --no-audit --no-fund --fetch-retries=1 "
                          "--fetch-retry-mintimeout=2000 --fetch-retry-maxtimeout=5000 2>&1"},
                         dir);
    if (npm.exit_code != 0) {
      ADD_FAILURE() << "npm ci of @mcap/core failed (exit " << npm.exit_code
                    << "); is the npm registry reachable?\n"
                    << npm.output;
    } else {
      fs::copy_file(dir / "package-lock.json", stamp, fs::copy_options::overwrite_existing);
    }
  }
  ::flock(lock, LOCK_UN);
  ::close(lock);
  return dir;
}

//! Runs `node check.mjs args...`; returns its exit code and parsed JSON output.
struct NodeResult {
  int exit_code;
  nlohmann::json json;
};
inline NodeResult run_node_reader(const std::filesystem::path& dir,
                                  const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"node", "check.mjs"};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto r = run(argv, dir);
  NodeResult out{r.exit_code, nlohmann::json::parse(r.output, nullptr, false)};
  if (out.json.is_discarded()) {
    ADD_FAILURE() << "node check.mjs printed no JSON (exit " << r.exit_code << "):\n" << r.output;
    out.json = nlohmann::json::object();
  }
  return out;
}

}  // namespace rig::record::testing
