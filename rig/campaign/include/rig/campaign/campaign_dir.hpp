#pragma once
// A campaign's folder (`rig campaign run --out DIR`):
//
//   campaign.yaml   the campaign file as it was given (the last `run`)
//   campaign.json   the index: name, and per run its id, labels and expectations
//   runs/<id>/      one folder per run (run_folder.hpp)
//   todo.txt        the run folders the last `run` handed to a backend, one a line
//   slurm/          the sbatch script, job ids, the array tasks' output
//   report/         what `rig campaign report` writes
//
// Every backend and `status`/`report` read the same files, so a campaign can
// be started with one backend, resumed with another and reported at any time.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rig/campaign/run_folder.hpp"
#include "rig/campaign/run_spec.hpp"
#include "rig/campaign/verdict.hpp"

namespace rig::campaign {

//! One run as the index lists it.
struct IndexedRun {
  std::string id{};
  RunSpec spec{};  //!< labels and expectations (no scenario text)
  RunFolder folder;
};

//! A run and what its folder says now.
struct RunStatus {
  const IndexedRun* run = nullptr;
  RunState state = RunState::pending;
  std::optional<nlohmann::json> result{};
  std::optional<nlohmann::json> record{};
  std::optional<RunVerdict> verdict{};  //!< for done runs
  bool failed() const { return verdict && !verdict->passed; }
};

struct StatusCounts {
  int runs = 0;
  int done = 0;
  int passed = 0;
  int failed = 0;
  int interrupted = 0;  //!< started, not ended: running now, or killed
  int pending = 0;
};

class CampaignDir {
 public:
  explicit CampaignDir(std::filesystem::path dir);
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path run_dir(const std::string& id) const { return dir_ / "runs" / id; }

  //! Writes campaign.yaml, campaign.json and every run's spec.json and scenario.yaml.
  void write(const CampaignFile& campaign, const std::vector<RunSpec>& runs) const;
  //! The runs of campaign.json; throws std::runtime_error if it is missing or unreadable.
  std::vector<IndexedRun> runs() const;
  //! The campaign's name and description from campaign.json.
  nlohmann::json header() const;

 private:
  std::filesystem::path dir_;
};

//! What the folder of `run` says now, with its verdict if it is done.
RunStatus status_of(const IndexedRun& run);
StatusCounts count(const std::vector<RunStatus>& statuses);

}  // namespace rig::campaign
