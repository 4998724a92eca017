#pragma once
// A campaign file (models/campaigns/*.yaml, docs/campaigns.md): a matrix of
// scenarios x fault sets x parameter samples x seeds x clocks x camera scales,
// with per-entry expectations. Loading validates everything, the fault kinds,
// devices and parameters of every fault set and the sampling ranges, and names
// file, line and key on a mistake (firmware_bridge::params::ParameterError), so
// nothing runs from a file with a typo.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rig::campaign {

//! What a run must end as (`expect:`).
enum class Expectation : std::uint8_t {
  landed,     //!< the landing judge's landed
  completed,  //!< the survival judge's completed (the time limit reached, nothing crashed)
  aborted,    //!< a clean abort on the ground, no crash
  survived,   //!< not crashed and never above the campaign's ceiling
};

std::string to_string(Expectation e);

//! A bound on one figure of result.json (`limits: {touchdown_offset_m: {max: 0.35}}`).
struct Limit {
  std::string key{};            //!< a figure of result.json, or max_height_m
  std::optional<double> min{};  //!< inclusive
  std::optional<double> max{};  //!< inclusive
};

//! The figures a limit may name.
const std::vector<std::string>& limit_keys();

//! A named list of faults added to each scenario of an entry; parameter values
//! may be sampling specs ({uniform: [lo, hi]} or {choice: [...]}).
struct FaultSet {
  std::string name{};
  YAML::Node faults{};               //!< the list as written
  std::vector<std::string> kinds{};  //!< the kinds in it, in order, without repeats
  std::string where{};               //!< FILE:LINE of the set
  bool sampled = false;              //!< holds at least one sampling spec
};

struct Entry {
  std::string name{};
  std::string description{};
  std::vector<std::filesystem::path> scenarios{};  //!< resolved scenario files
  std::vector<std::uint64_t> seeds{};
  std::vector<std::string> clocks{};  //!< "" = the scenario's own
  std::vector<double> camera_scales{};
  std::vector<FaultSet> fault_sets{};  //!< empty: the scenarios as they are
  int samples = 1;                     //!< draws of the sampled parameters per fault set
  YAML::Node overrides{};              //!< top-level scenario keys replaced (a map or null)
  std::optional<double> time_limit_s{};
  Expectation expect = Expectation::survived;
  std::vector<Limit> limits{};
  std::string where{};  //!< FILE:LINE of the entry
};

//! Resource requests and throttling of the Slurm backend (`slurm:`).
struct SlurmResources {
  int cpus_per_task = 2;
  int mem_mb = 2048;
  int time_limit_min = 30;    //!< per array task
  std::string partition{};    //!< empty: the cluster's default
  int array_throttle = 0;     //!< at most this many tasks at once (`--array=...%N`); 0: no limit
  int max_array_size = 1000;  //!< tasks per sbatch submission (the cluster's MaxArraySize)
  std::vector<std::string> extra_options{};  //!< more `#SBATCH` lines, e.g. "--account=x"
};

struct CampaignFile {
  std::string name{};
  std::string description{};
  std::filesystem::path file{};
  std::uint64_t seed = 1;   //!< seeds the sampling of fault parameters
  double ceiling_m = 20.0;  //!< `expect: survived` fails above it (MBZIRC's safety ceiling)
  SlurmResources slurm{};
  std::vector<Entry> entries{};

  //! Loads and validates `file`; scenario names resolve to `models_dir`/scenarios/<name>.yaml,
  //! paths ending in .yaml to the campaign file's folder. Throws ParameterError.
  static CampaignFile load(const std::filesystem::path& file,
                           const std::filesystem::path& models_dir);
};

}  // namespace rig::campaign
