#include "rig/campaign/campaign_command.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <set>
#include <thread>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/campaign/report.hpp"

namespace rig::campaign {
namespace {

namespace fs = std::filesystem;
constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitStopped = 130;

// Holds an exclusive lock on DIR/campaign.lock for the life of a `run`.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) {
    fs::create_directories(dir);
    fd_ = ::open((dir / "campaign.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0 || ::flock(fd_, LOCK_EX | LOCK_NB) != 0)
      throw std::runtime_error("another `rig campaign run` is using " + dir.string());
  }
  ~FolderLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

std::string label_of(const RunSpec& r) {
  std::string label = r.entry + "/" + r.scenario;
  if (!r.fault_set.empty()) label += "/" + r.fault_set + "#" + std::to_string(r.sample);
  return label + "/seed " + std::to_string(r.seed);
}

std::string fault_text(const RunSpec& s) {
  return s.fault_set.empty() ? "-" : s.fault_set + "#" + std::to_string(s.sample);
}

void print_dry_run(const std::vector<RunSpec>& runs, const std::set<std::string>& selected,
                   const CampaignDir& dir, bool retry_failed) {
  std::printf("%-16s  %-20s  %-24s  %-26s  %6s  %-10s  %5s  %s\n", "run", "entry", "scenario",
              "fault set", "seed", "clock", "scale", "state");
  int to_run = 0;
  for (const auto& r : runs) {
    IndexedRun indexed{r.id(), r, RunFolder(dir.run_dir(r.id()))};
    const auto s = status_of(indexed);
    const bool runs_now =
        selected.count(r.id()) > 0 && (s.state != RunState::done || (retry_failed && s.failed()));
    to_run += runs_now ? 1 : 0;
    const std::string state = s.state != RunState::done ? to_string(s.state)
                              : s.failed()              ? "done, failed"
                                                        : "done, passed";
    std::printf("%-16s  %-20s  %-24s  %-26s  %6llu  %-10s  %5.2f  %s%s\n", r.id().c_str(),
                r.entry.c_str(), r.scenario.c_str(), fault_text(r).c_str(),
                static_cast<unsigned long long>(r.seed), r.clock.c_str(), r.camera_scale,
                state.c_str(), runs_now ? "" : " (skipped)");
  }
  std::printf("%zu runs, %d to run, folder %s (dry run: nothing written)\n", runs.size(), to_run,
              dir.dir().c_str());
}

void print_summary(const ReportSummary& sum, const CampaignDir& dir) {
  const auto& c = sum.counts;
  std::printf("campaign: %d runs, %d done: %d passed, %d failed; %d not done\n", c.runs, c.done,
              c.passed, c.failed, c.runs - c.done);
  for (const auto& g : sum.per_scenario)
    std::printf("  %-28s %3d/%-3d passed, 95 %% Wilson [%.1f %%, %.1f %%]\n", g.name.c_str(),
                g.passed, g.runs, 100 * g.wilson95.lo, 100 * g.wilson95.hi);
  std::printf("report: %s/report/report.md, report.html, junit.xml%s\n", dir.dir().c_str(),
              sum.plot_problem.empty() ? "" : (" (no plots: " + sum.plot_problem + ")").c_str());
}

int exit_code_of(const StatusCounts& c) {
  return c.failed > 0 || c.done < c.runs ? kExitFailed : 0;
}

}  // namespace

volatile int CampaignCommand::stop_requested = 0;

CampaignCommand::CampaignCommand(CLI::App& parent, CampaignDefaults defaults)
    : defaults_(std::move(defaults)) {
  command_ = parent.add_subcommand(
      "campaign", "fault-injection campaigns: many runs from a campaign file (docs/campaigns.md)");
  command_->require_subcommand(1);
  backend_.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  backend_.exec = {defaults_.rig_binary, defaults_.models_dir, defaults_.autonomy_binary};

  run_ = command_->add_subcommand("run", "run (or resume) a campaign: every run not done yet");
  run_->add_option("file", file_, "campaign file (models/campaigns/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  run_->add_option("--out", dir_, "campaign folder (default runs/campaign-<name>)");
  run_->add_option("--backend", backend_.backend, "local | parallel | slurm")
      ->check(CLI::IsMember({"local", "parallel", "slurm"}))
      ->capture_default_str();
  run_->add_option("--jobs,-j", backend_.jobs, "runs at once (local; per host for parallel)")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  run_->add_flag("--retry-failed", retry_failed_, "run again the runs whose expectations failed");
  run_->add_option("--filter", filter_,
                   "only runs whose label (entry/scenario/fault_set#sample/seed N) contains this");
  run_->add_flag("--dry-run", dry_run_, "list the runs and what would run; write nothing");
  run_->add_option("--sshloginfile", backend_.sshloginfile,
                   "parallel: GNU parallel's --sshloginfile (run folders on a shared path)");
  run_->add_flag("--wait", backend_.wait, "slurm: wait for the job array and report");
  run_->add_flag("--no-report", no_report_, "do not write the report at the end");
  run_->add_option("--models", backend_.exec.models_dir, "models/ folder")
      ->check(CLI::ExistingDirectory);
  run_->add_option("--autonomy", backend_.exec.autonomy_binary, "the autonomy program")
      ->check(CLI::ExistingFile);

  status_ = command_->add_subcommand("status", "how far a campaign is (while it runs and after)");
  status_->add_option("dir", dir_, "campaign folder")->required()->check(CLI::ExistingDirectory);

  report_ = command_->add_subcommand(
      "report", "write DIR/report/: Markdown, HTML, plots, JUnit XML; exit 1 if a run failed");
  report_->add_option("dir", dir_, "campaign folder")->required()->check(CLI::ExistingDirectory);
  report_->add_flag("--no-plots", no_plots_, "skip the matplotlib plots");

  run_one_ = command_->add_subcommand("run-one",
                                      "execute one run folder (what every backend's workers call)");
  run_one_->add_option("dir", dir_, "run folder")->required()->check(CLI::ExistingDirectory);
  run_one_->add_option("--models", backend_.exec.models_dir, "models/ folder")
      ->check(CLI::ExistingDirectory);
  run_one_->add_option("--autonomy", backend_.exec.autonomy_binary, "the autonomy program")
      ->check(CLI::ExistingFile);
}

int CampaignCommand::run() {
  try {
    if (run_->parsed()) return run_campaign();
    if (status_->parsed()) return show_status();
    if (report_->parsed()) return write_report_command();
    if (run_one_->parsed()) return run_one();
  } catch (const firmware_bridge::params::ParameterError& e) {
    std::fprintf(stderr, "rig: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rig campaign: %s\n", e.what());
    return kExitBadInput;
  }
  return kExitBadInput;
}

int CampaignCommand::run_campaign() {
  const auto campaign = CampaignFile::load(file_, backend_.exec.models_dir);
  const auto runs = expand(campaign);
  // --filter narrows what runs now; the index keeps every run, so reports see the campaign.
  std::set<std::string> selected;
  for (const auto& r : runs)
    if (label_of(r).find(filter_) != std::string::npos) selected.insert(r.id());
  if (selected.empty()) throw std::runtime_error("no run's label contains '" + filter_ + "'");
  const CampaignDir dir(dir_.empty() ? "runs/campaign-" + campaign.name : dir_);
  if (dry_run_) {
    print_dry_run(runs, selected, dir, retry_failed_);
    return 0;
  }
  FolderLock lock(dir.dir());
  dir.write(campaign, runs);
  const auto indexed = dir.runs();
  std::vector<const IndexedRun*> todo;
  int done = 0;
  for (const auto& r : indexed) {
    const auto s = status_of(r);
    const bool wanted = s.state != RunState::done || (retry_failed_ && s.failed());
    if (wanted && selected.count(r.id) > 0)
      todo.push_back(&r);
    else if (s.state == RunState::done)
      ++done;
  }
  backend_.slurm = campaign.slurm;
  std::printf("campaign %s: %zu runs, %d done, %zu to run (%s backend, %d jobs) in %s\n",
              campaign.name.c_str(), indexed.size(), done, todo.size(), backend_.backend.c_str(),
              backend_.jobs, dir.dir().c_str());
  std::fflush(stdout);
  Progress progress(static_cast<int>(todo.size()), ::isatty(STDOUT_FILENO) == 1);
  const int code = run_backend(dir, todo, backend_, progress, stop_requested);
  progress.finish();
  if (code == kExitStopped || stop_requested) {
    std::printf("campaign: stopped; `rig campaign run` again resumes\n");
    return kExitStopped;
  }
  if (backend_.backend == "slurm" && !backend_.wait) return code;
  if (no_report_)
    return code != 0 ? code : exit_code_of(count([&] {
      std::vector<RunStatus> s;
      for (const auto& r : indexed) s.push_back(status_of(r));
      return s;
    }()));
  const auto sum = write_report(dir, {backend_.exec.rig_binary, defaults_.plot_script});
  print_summary(sum, dir);
  return code != 0 ? code : exit_code_of(sum.counts);
}

int CampaignCommand::show_status() {
  const CampaignDir dir(dir_);
  const auto runs = dir.runs();
  std::vector<RunStatus> statuses;
  for (const auto& r : runs) statuses.push_back(status_of(r));
  std::map<std::string, std::vector<RunStatus>> per_entry;
  for (const auto& s : statuses) per_entry[s.run->spec.entry].push_back(s);
  std::printf("campaign %s in %s\n", dir.header().value("name", std::string("?")).c_str(),
              dir.dir().c_str());
  std::printf("  %-24s %6s %6s %7s %7s %12s %8s\n", "entry", "runs", "done", "passed", "failed",
              "interrupted", "pending");
  auto line = [](const std::string& name, const StatusCounts& c) {
    std::printf("  %-24s %6d %6d %7d %7d %12d %8d\n", name.c_str(), c.runs, c.done, c.passed,
                c.failed, c.interrupted, c.pending);
  };
  for (const auto& [entry, s] : per_entry) line(entry, count(s));
  line("all", count(statuses));
  std::printf(
      "  (interrupted: started and not ended, i.e. running now or killed; a resume runs "
      "them again)\n");
  return 0;
}

int CampaignCommand::write_report_command() {
  const CampaignDir dir(dir_);
  const auto sum =
      write_report(dir, {backend_.exec.rig_binary, no_plots_ ? fs::path() : defaults_.plot_script});
  print_summary(sum, dir);
  return sum.counts.failed > 0 ? kExitFailed : 0;
}

int CampaignCommand::run_one() {
  RunFolder folder(fs::absolute(dir_));
  RunFolder::stop_requested = 0;
  folder.execute(backend_.exec);
  return RunFolder::stop_requested ? kExitStopped : 0;
}

}  // namespace rig::campaign
