#pragma once
// Helpers of the campaign tests: scratch folders and files, and a campaign
// folder fabricated from result.json files written by the test itself.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace campaign_test {

namespace fs = std::filesystem;

inline const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
inline const fs::path kBinary = HILRIG_TEST_BINARY_DIR;

inline fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig-campaign-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline fs::path write_text(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return file;
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace campaign_test
