#pragma once
// `rig campaign run|status|report|run-one`: the command-line face of the
// campaign engine (docs/campaigns.md). `rig`'s main adds it to its CLI.
//
// Exit codes: 0 done and every expectation met (run, report), or printed (status);
// 1 an expectation failed, or runs are not done; 2 a bad campaign file or folder;
// 130 stopped by SIGINT/SIGTERM (a resume continues).

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

#include "rig/campaign/backends.hpp"

namespace rig::campaign {

//! Where the rig's programs and data are, as `rig run` finds them.
struct CampaignDefaults {
  std::filesystem::path rig_binary{};
  std::filesystem::path models_dir{};
  std::filesystem::path autonomy_binary{};
  std::filesystem::path plot_script{};  //!< scripts/plot_campaign.py
};

class CampaignCommand {
 public:
  CampaignCommand(CLI::App& parent, CampaignDefaults defaults);
  //! True if the command line named `rig campaign ...`.
  bool parsed() const { return command_->parsed(); }
  //! Runs the parsed subcommand; returns the exit code.
  int run();

  //! Set by the signal handler of `rig`.
  static volatile int stop_requested;

 private:
  int run_campaign();
  int show_status();
  int write_report_command();
  int run_one();

  CampaignDefaults defaults_;
  CLI::App* command_ = nullptr;
  CLI::App* run_ = nullptr;
  CLI::App* status_ = nullptr;
  CLI::App* report_ = nullptr;
  CLI::App* run_one_ = nullptr;
  std::string file_{};
  std::string dir_{};
  BackendOptions backend_{};
  std::string filter_{};
  bool retry_failed_ = false;
  bool dry_run_ = false;
  bool no_report_ = false;
  bool no_plots_ = false;
};

}  // namespace rig::campaign
