#pragma once
// Child processes for the rig_record integration tests: run a program to the
// end capturing its stdout, or start one whose stdout we read line by line
// and that we kill.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rig::record::testing {

//! A started child with its stdout on a pipe.
class Child {
 public:
  //! Starts `argv[0]` (searched in PATH) in `cwd` with stdout to a pipe, stderr inherited.
  Child(const std::vector<std::string>& argv, const std::filesystem::path& cwd = {}) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork failed");
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      ::_exit(127);
    }
    ::close(fds[1]);
    out_ = ::fdopen(fds[0], "r");
  }
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      wait();
    }
    if (out_) std::fclose(out_);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  //! The next line of the child's stdout (without newline), nullopt at EOF.
  std::optional<std::string> read_line() {
    std::string line;
    for (int c; (c = std::fgetc(out_)) != EOF;) {
      if (c == '\n') return line;
      line += static_cast<char>(c);
    }
    if (line.empty()) return std::nullopt;
    return line;
  }
  //! Everything the child still writes to stdout.
  std::string read_all() {
    std::string all;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, out_)) > 0;) all.append(buf, n);
    return all;
  }
  //! Sends SIGKILL.
  void kill() { ::kill(pid_, SIGKILL); }
  //! Waits for the end; returns the wait status.
  int wait() {
    int status = 0;
    if (pid_ > 0) ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_ = -1;
  std::FILE* out_ = nullptr;
};

//! Result of run().
struct RunResult {
  int exit_code;       //!< exit status, or 128 + signal
  std::string output;  //!< stdout
};

//! Runs `argv` to completion in `cwd`.
inline RunResult run(const std::vector<std::string>& argv, const std::filesystem::path& cwd = {}) {
  Child child(argv, cwd);
  std::string out = child.read_all();
  const int status = child.wait();
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return {code, out};
}

}  // namespace rig::record::testing
