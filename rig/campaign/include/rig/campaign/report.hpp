#pragma once
// `rig campaign report DIR`: the aggregated report of a campaign folder, from
// the runs' own files only, so it works while a campaign runs and after.
//
//   report/report.md     pass rates per scenario, fault kind and entry with Wilson 95 %
//                        intervals, touchdown figures, the failing runs with their
//                        seeds and one command line each that reproduces the run
//   report/report.html   the same, with the plots
//   report/junit.xml     one test case per run (CI systems show them)
//   report/summary.json  the figures above, for programs
//   report/runs.csv      one row per run (the plot script reads it)
//   report/*.png         scripts/plot_campaign.py: pass rates, touchdown time and offset

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rig/campaign/campaign_dir.hpp"

namespace rig::campaign {

//! Pass rate of a group of done runs.
struct GroupRate {
  std::string name{};
  int runs = 0;
  int passed = 0;
  Interval wilson95{};
};

struct ReportOptions {
  std::filesystem::path rig_binary{};   //!< named in the reproducing commands
  std::filesystem::path plot_script{};  //!< empty: no plots
};

struct ReportSummary {
  StatusCounts counts{};
  std::vector<GroupRate> per_scenario{};
  std::vector<GroupRate> per_fault_kind{};  //!< "none" for runs without faults
  std::vector<GroupRate> per_entry{};
  std::string plot_problem{};  //!< why the plots are missing, if they are
};

//! The pass rates of done runs grouped by `key_of` (a run may fall in several groups).
std::vector<GroupRate> group_rates(
    const std::vector<RunStatus>& statuses,
    const std::function<std::vector<std::string>(const RunStatus&)>& key_of);

//! Writes DIR/report/ and returns its figures.
ReportSummary write_report(const CampaignDir& campaign, const ReportOptions& options);

}  // namespace rig::campaign
