#pragma once
// Scratch files for the rig_record tests, one folder per test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace rig::record::testing {

//! The folder of the running test program (build/tests/), where mcap_test_writer lives too.
//! Found from /proc/self/exe because HILRIG_BINARY_DIR does not reach the tests: hilrig_test
//! passes both variables as one ENVIRONMENT list, and only the first survives.
inline std::filesystem::path test_program_dir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path();
}

//! An empty folder for the current test, below build/test-output/rig_record/, kept for inspection.
inline std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = test_program_dir().parent_path() / "test-output" / "rig_record" /
             (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace rig::record::testing
