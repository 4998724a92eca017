#pragma once
// The rig's children (one autonomy per MAV, the base station) as processes it
// owns: each runs in its own process group with its output in a log file, dies
// with the rig (PR_SET_PDEATHSIG) even when the rig is killed with SIGKILL, and
// is stopped with SIGTERM, then SIGKILL after a grace period. Stopping signals
// the whole group, so grandchildren a child started do not become orphans.

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace rig::supervisor {

struct ChildSpec {
  std::string name{};                //!< for messages and result.json, e.g. "autonomy-mav1"
  std::vector<std::string> argv{};   //!< program and arguments; argv[0] is looked up in PATH
  std::filesystem::path log_path{};  //!< stdout and stderr go here (appended); empty: inherit
  std::filesystem::path working_directory{};         //!< empty: the rig's
  std::map<std::string, std::string> environment{};  //!< added to the rig's environment
};

//! How a child ended.
struct ExitStatus {
  bool exited = false;         //!< returned from main or called exit
  int code = 0;                //!< exit code when `exited`
  int signal = 0;              //!< terminating signal otherwise
  bool stopped_by_us = false;  //!< we asked it to stop (SIGTERM/SIGKILL from terminate())

  //! A clean exit (code 0) or one we asked for.
  bool ok() const { return stopped_by_us || (exited && code == 0); }
  //! "exited with code 3", "killed by SIGSEGV", ...
  std::string describe() const;
};

class ChildProcess {
 public:
  //! Starts the child; throws std::system_error naming the program when it cannot.
  explicit ChildProcess(ChildSpec spec);
  //! Stops the child (terminate with a short grace) if it still runs.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  const ChildSpec& spec() const { return spec_; }

  //! Non-blocking: the exit status once the child has ended (reaped).
  std::optional<ExitStatus> poll();
  bool running() { return !poll().has_value(); }
  //! SIGTERM to the group without waiting, so the caller can keep serving the
  //! child's devices while it shuts down cleanly (e.g. releases control).
  void request_stop();
  //! SIGTERM to the group, then SIGKILL after `grace`; returns when reaped.
  ExitStatus terminate(std::chrono::milliseconds grace = std::chrono::milliseconds(2000));
  //! Blocks up to `timeout` for the child to end by itself.
  std::optional<ExitStatus> wait_for(std::chrono::milliseconds timeout);

 private:
  void kill_group(int signal);

  ChildSpec spec_;
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
  bool stop_requested_ = false;
};

}  // namespace rig::supervisor
