// Real child processes: exit codes, crashes, stopping, grandchildren, and
// children dying with a killed rig.
#include "rig/supervisor/child_process.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <thread>

namespace rig::supervisor {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const auto dir =
      fs::temp_directory_path() / ("hilrig-sup-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

bool process_exists(pid_t pid) {
  // A zombie still "exists" for kill(); look at its state too.
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  if (!stat) return false;
  std::string pid_field, comm, state;
  stat >> pid_field >> comm >> state;
  return state != "Z";
}

pid_t read_pid(const fs::path& file) {
  for (int i = 0; i < 500; ++i) {
    std::ifstream in(file);
    pid_t pid = 0;
    if (in >> pid && pid > 0) return pid;
    std::this_thread::sleep_for(5ms);
  }
  return -1;
}

bool gone_within(pid_t pid, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (!process_exists(pid)) return true;
    std::this_thread::sleep_for(5ms);
  }
  return false;
}

TEST(ChildProcess, ReportsExitCodeAndCapturesOutput) {
  const auto dir = scratch("exit");
  ChildProcess child({.name = "t",
                      .argv = {"sh", "-c", "echo hello from child; exit 3"},
                      .log_path = dir / "t.log"});
  const auto status = child.wait_for(5s);
  ASSERT_TRUE(status);
  EXPECT_TRUE(status->exited);
  EXPECT_EQ(status->code, 3);
  EXPECT_FALSE(status->ok());
  EXPECT_EQ(status->describe(), "exited with code 3");
  std::ifstream log(dir / "t.log");
  std::string line;
  std::getline(log, line);
  EXPECT_EQ(line, "hello from child");
  fs::remove_all(dir);
}

TEST(ChildProcess, ACrashIsReportedBySignalName) {
  ChildProcess child({.name = "crash", .argv = {"sh", "-c", "kill -SEGV $$"}});
  const auto status = child.wait_for(5s);
  ASSERT_TRUE(status);
  EXPECT_FALSE(status->exited);
  EXPECT_EQ(status->signal, SIGSEGV);
  EXPECT_FALSE(status->ok());
  EXPECT_EQ(status->describe(), "killed by SIGSEGV");
}

TEST(ChildProcess, TerminateStopsAPoliteChildWithSigterm) {
  ChildProcess child({.name = "sleep", .argv = {"sleep", "30"}});
  EXPECT_TRUE(child.running());
  const auto start = std::chrono::steady_clock::now();
  const auto status = child.terminate(2s);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 1500ms);
  EXPECT_EQ(status.signal, SIGTERM);
  EXPECT_TRUE(status.ok());
}

TEST(ChildProcess, TerminateKillsAChildThatIgnoresSigterm) {
  ChildProcess child(
      {.name = "stubborn", .argv = {"sh", "-c", "trap '' TERM; while :; do sleep 0.05; done"}});
  std::this_thread::sleep_for(100ms);  // let the shell install its trap
  const auto status = child.terminate(300ms);
  EXPECT_EQ(status.signal, SIGKILL);
  EXPECT_TRUE(status.stopped_by_us);
}

TEST(ChildProcess, GrandchildrenDoNotOutliveTheChild) {
  const auto dir = scratch("grand");
  const auto pid_file = dir / "grandchild.pid";
  ChildProcess child(
      {.name = "parent",
       .argv = {"sh", "-c", "sleep 30 & echo $! > " + pid_file.string() + "; wait"}});
  const pid_t grandchild = read_pid(pid_file);
  ASSERT_GT(grandchild, 0);
  EXPECT_TRUE(process_exists(grandchild));
  child.terminate(1s);
  EXPECT_TRUE(gone_within(grandchild, 2s)) << "grandchild " << grandchild << " became an orphan";
  fs::remove_all(dir);
}

TEST(ChildProcess, ChildrenDieWhenTheRigIsKilled) {
  const auto dir = scratch("rigdeath");
  const auto pid_file = dir / "child.pid";
  // A stand-in rig process that starts a child and then waits to be killed.
  const pid_t rig = ::fork();
  ASSERT_GE(rig, 0);
  if (rig == 0) {
    ChildProcess child({.name = "orphan-candidate", .argv = {"sleep", "30"}});
    std::ofstream(pid_file) << child.pid() << "\n";
    for (;;) ::pause();
  }
  const pid_t child = read_pid(pid_file);
  ASSERT_GT(child, 0);
  EXPECT_TRUE(process_exists(child));
  ::kill(rig, SIGKILL);
  ::waitpid(rig, nullptr, 0);
  EXPECT_TRUE(gone_within(child, 2s)) << "child " << child << " outlived the killed rig";
  fs::remove_all(dir);
}

TEST(ChildProcess, AMissingProgramIsAClearError) {
  try {
    ChildProcess child({.name = "ghost", .argv = {"/nonexistent/autonomy"}});
    FAIL() << "started a program that does not exist";
  } catch (const std::system_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent/autonomy"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("ghost"));
  }
}

}  // namespace
}  // namespace rig::supervisor
