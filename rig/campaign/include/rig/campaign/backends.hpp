#pragma once
// The engines that execute a campaign's runs. Each hands every run folder to
// `rig campaign run-one RUN_DIR` (run_folder.hpp's execute), which does the
// bookkeeping, so the backends only decide where and when runs execute:
//
//   local     a worker pool on this machine (default jobs = cores)
//   parallel  GNU parallel (`--sshloginfile` passes through for many hosts; the
//             run folders and the rig must then be on the same path everywhere)
//   slurm     an sbatch script with a job array, one task per run, resources and
//             `--array` throttling from the campaign file's `slurm:` section

#include <filesystem>
#include <string>
#include <vector>

#include "rig/campaign/campaign_dir.hpp"
#include "rig/campaign/progress.hpp"

namespace rig::campaign {

struct BackendOptions {
  std::string backend = "local";         //!< local, parallel or slurm
  int jobs = 1;                          //!< runs at once (local; per host for parallel)
  ExecOptions exec{};                    //!< how workers start `rig run`
  std::filesystem::path sshloginfile{};  //!< parallel: its --sshloginfile
  bool wait = false;                     //!< slurm: wait for the array to finish
  SlurmResources slurm{};
};

//! Executes (or, for slurm without wait, submits) the runs in `todo`, showing progress.
//! Returns 0, or 130 when stopped by SIGINT/SIGTERM (`stop_flag` set), or 1 when the
//! backend itself failed. Throws std::runtime_error when it cannot start.
int run_backend(const CampaignDir& campaign, const std::vector<const IndexedRun*>& todo,
                const BackendOptions& options, Progress& progress, const volatile int& stop_flag);

//! The sbatch script of one chunk of runs (the array task reads its line of `todo_file`).
std::string sbatch_script(const std::string& job_name, const SlurmResources& resources,
                          const std::filesystem::path& todo_file,
                          const std::filesystem::path& output_dir, const ExecOptions& exec);

//! The command line a worker runs for one run folder.
std::vector<std::string> run_one_argv(const ExecOptions& exec, const std::string& run_dir);

}  // namespace rig::campaign
