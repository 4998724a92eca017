#pragma once
// Scratch files for the rig_record tests, one folder per test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace rig::record::testing {

inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  // Inside the build folder when ctest runs us, so the files can be looked at afterwards.
  const char* binary = std::getenv("HILRIG_BINARY_DIR");
  const std::filesystem::path base = binary ? std::filesystem::path(binary) / "test-output"
                                            : std::filesystem::temp_directory_path() /
                                                  ("rig_record_" + std::to_string(::getpid()));
  auto dir = base / "rig_record" / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace rig::record::testing
