#pragma once
// One run's folder in a campaign (DIR/runs/<id>/) and its bookkeeping, the
// same whichever backend executes it:
//
//   spec.json      the run specification; its SHA-256 names the folder
//   scenario.yaml  the run's complete scenario (`rig run` reads it)
//   attempts.log   one line per start and per end of an attempt (appended)
//   rig.log        the output of `rig run`
//   result.json    written by `rig run` at its end
//   run.json       written last, by the executor, when `rig run` has ended:
//                  exit status, wall time, host, largest height (the ceiling)
//
// A run is done when run.json exists and result.json matches the spec (or rig
// ended without one, which is recorded as such); anything else, an interrupted
// attempt included, runs again on resume. Files are written through a
// temporary and a rename, so a kill at any moment leaves either the old or the
// new file, never half of one.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "rig/campaign/run_spec.hpp"

namespace rig::campaign {

enum class RunState : std::uint8_t {
  pending,      //!< never started
  interrupted,  //!< started, not ended (killed, or running right now)
  done,         //!< ended; run.json written
};

std::string to_string(RunState s);

//! How `rig campaign run-one` starts `rig run`.
struct ExecOptions {
  std::filesystem::path rig_binary{};       //!< the rig program
  std::filesystem::path models_dir{};       //!< empty: the rig's default
  std::filesystem::path autonomy_binary{};  //!< empty: the rig's default
};

class RunFolder {
 public:
  explicit RunFolder(std::filesystem::path dir) : dir_(std::move(dir)) {}
  const std::filesystem::path& dir() const { return dir_; }

  //! Writes spec.json and scenario.yaml if absent; throws std::runtime_error if the folder
  //! holds another specification (a hash collision or a hand-edited folder).
  void prepare(const RunSpec& spec) const;
  RunState state() const;
  //! result.json, if present and parseable.
  std::optional<nlohmann::json> result() const;
  //! run.json, if present and parseable.
  std::optional<nlohmann::json> record() const;
  //! Attempts started and ended so far (lines of attempts.log).
  int starts() const;
  int ends() const;

  //! Executes the run: records the start, runs `rig run` on scenario.yaml into this folder,
  //! writes run.json and records the end. Returns rig's exit code (128 + signal when killed).
  //! A SIGTERM/SIGINT to the caller stops rig (set by `stop_requested`).
  int execute(const ExecOptions& options) const;
  //! The command line that reproduces the run (`rig run ...` into `out_dir`).
  std::string reproduce_command(const std::filesystem::path& rig_binary,
                                const std::string& out_dir) const;

  //! For execute(): set from a signal handler to stop the run.
  static volatile int stop_requested;

 private:
  void append_attempt(const std::string& line) const;
  int count_attempts(const std::string& word) const;

  std::filesystem::path dir_;
};

//! The largest true height of any MAV in a run folder's series/trajectories.csv [m];
//! none when the file is missing or has no MAV rows.
std::optional<double> max_mav_height_m(const std::filesystem::path& run_dir);

//! Writes `text` to `file` through a temporary beside it and a rename.
void write_file_atomically(const std::filesystem::path& file, const std::string& text);
std::string read_file(const std::filesystem::path& file);

}  // namespace rig::campaign
