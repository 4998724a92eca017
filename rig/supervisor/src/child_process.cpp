#include "rig/supervisor/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace rig::supervisor {
namespace {

// The child reports a failed exec through this pipe (closed on a successful exec).
[[noreturn]] void child_fail(int report_fd, int error) {
  const ssize_t ignored = ::write(report_fd, &error, sizeof error);
  (void)ignored;
  ::_exit(127);
}

[[noreturn]] void run_child(const ChildSpec& spec, pid_t rig_pid, int report_fd) {
  ::setpgid(0, 0);
  // Die with the rig; and if it died before this line ran, go now.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != rig_pid) ::_exit(126);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  if (!spec.log_path.empty()) {
    const int log = ::open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (log < 0) child_fail(report_fd, errno);
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
  }
  const int null_in = ::open("/dev/null", O_RDONLY);
  if (null_in >= 0) ::dup2(null_in, STDIN_FILENO);
  if (!spec.working_directory.empty() && ::chdir(spec.working_directory.c_str()) < 0) {
    child_fail(report_fd, errno);
  }
  for (const auto& [key, value] : spec.environment) ::setenv(key.c_str(), value.c_str(), 1);
  std::vector<char*> argv;
  for (const auto& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execvp(argv[0], argv.data());
  child_fail(report_fd, errno);
}

ExitStatus decode(int wait_status, bool stopped_by_us) {
  ExitStatus s;
  s.stopped_by_us = stopped_by_us;
  if (WIFEXITED(wait_status)) {
    s.exited = true;
    s.code = WEXITSTATUS(wait_status);
  } else if (WIFSIGNALED(wait_status)) {
    s.signal = WTERMSIG(wait_status);
  }
  return s;
}

}  // namespace

std::string ExitStatus::describe() const {
  if (exited) return "exited with code " + std::to_string(code);
  const char* name = ::sigabbrev_np(signal);
  return std::string("killed by SIG") + (name ? name : std::to_string(signal).c_str());
}

ChildProcess::ChildProcess(ChildSpec spec) : spec_(std::move(spec)) {
  if (spec_.argv.empty())
    throw std::invalid_argument("child '" + spec_.name + "': empty command line");
  int report[2];
  if (::pipe2(report, O_CLOEXEC) < 0)
    throw std::system_error(errno, std::generic_category(), "pipe2");
  const pid_t rig_pid = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(report[0]);
    ::close(report[1]);
    throw std::system_error(errno, std::generic_category(), "fork for " + spec_.name);
  }
  if (pid_ == 0) {
    ::close(report[0]);
    run_child(spec_, rig_pid, report[1]);
  }
  // Also set the group from the parent, so kill_group works even before the child ran.
  ::setpgid(pid_, pid_);
  ::close(report[1]);
  int child_errno = 0;
  const ssize_t n = ::read(report[0], &child_errno, sizeof child_errno);
  ::close(report[0]);
  if (n == sizeof child_errno) {
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    throw std::system_error(child_errno, std::generic_category(),
                            "start " + spec_.name + " (" + spec_.argv[0] + ")");
  }
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !status_) terminate(std::chrono::milliseconds(500));
}

std::optional<ExitStatus> ChildProcess::poll() {
  if (status_ || pid_ <= 0) return status_;
  int wait_status = 0;
  const pid_t r = ::waitpid(pid_, &wait_status, WNOHANG);
  if (r == pid_) {
    status_ = decode(wait_status, stop_requested_);
    // The child is gone; take its group with it so nothing it started lingers.
    kill_group(SIGKILL);
  }
  return status_;
}

std::optional<ExitStatus> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!poll() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return status_;
}

void ChildProcess::kill_group(int signal) {
  if (pid_ > 0) ::kill(-pid_, signal);
}

void ChildProcess::request_stop() {
  if (poll()) return;
  stop_requested_ = true;
  kill_group(SIGTERM);
}

ExitStatus ChildProcess::terminate(std::chrono::milliseconds grace) {
  if (poll()) return *status_;
  stop_requested_ = true;
  kill_group(SIGTERM);
  if (!wait_for(grace)) {
    kill_group(SIGKILL);
    int wait_status = 0;
    ::waitpid(pid_, &wait_status, 0);
    status_ = decode(wait_status, true);
  }
  return *status_;
}

}  // namespace rig::supervisor
