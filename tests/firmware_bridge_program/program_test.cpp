// The programs' shared exit codes and signal handling.
#include "firmware_bridge/program/program.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <stdexcept>

#include "firmware_bridge/params/parameter_file.hpp"

namespace {

using firmware_bridge::program::kExitBadConfiguration;
using firmware_bridge::program::kExitRuntimeFailure;
using firmware_bridge::program::run_reporting_errors;
using ::testing::HasSubstr;

TEST(Program, TheBodysExitCodeIsReturned) {
  EXPECT_EQ(run_reporting_errors("test", [] { return 0; }), 0);
  EXPECT_EQ(run_reporting_errors("test", [] { return 7; }), 7);
}

TEST(Program, ABadParameterFileIsExitTwoAndNamedWithTheProgram) {
  ::testing::internal::CaptureStderr();
  const int code = run_reporting_errors("autonomy", []() -> int {
    throw firmware_bridge::params::ParameterError("m.yaml:3: gain: expected a number");
  });
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, kExitBadConfiguration);
  EXPECT_EQ(code, 2);
  EXPECT_THAT(err, HasSubstr("autonomy: bad parameter file: m.yaml:3: gain: expected a number"));
}

TEST(Program, AnyOtherFailureIsExitOne) {
  ::testing::internal::CaptureStderr();
  const int code =
      run_reporting_errors("rig", []() -> int { throw std::runtime_error("no such device"); });
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, kExitRuntimeFailure);
  EXPECT_EQ(code, 1);
  EXPECT_THAT(err, HasSubstr("rig: no such device"));
}

std::atomic<int> g_stops{0};
void count_stop(int) {
  ++g_stops;
}

TEST(Program, SigintAndSigtermCallTheHandlerAndSigpipeIsIgnored) {
  firmware_bridge::program::install_stop_signals(count_stop);
  std::raise(SIGINT);
  std::raise(SIGTERM);
  std::raise(SIGPIPE);  // would end the test process if it were not ignored
  EXPECT_EQ(g_stops.load(), 2);
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGPIPE, SIG_DFL);
}

}  // namespace
