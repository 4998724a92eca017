#include "rig/campaign/backends.hpp"

#include <unistd.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "rig/supervisor/child_process.hpp"

namespace rig::campaign {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using supervisor::ChildProcess;

std::string quoted(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string label_of(const IndexedRun& r, const RunStatus& s) {
  std::string text = r.id + " " + r.spec.entry + "/" + r.spec.scenario;
  if (!r.spec.fault_set.empty()) text += "/" + r.spec.fault_set;
  text += " seed " + std::to_string(r.spec.seed) + ": ";
  if (!s.verdict) return text + to_string(s.state);
  return text + s.verdict->outcome + (s.verdict->passed ? "" : " (FAILED)");
}

// Which runs of `todo` ended since the start, from their folders (parallel, slurm).
class FolderWatch {
 public:
  explicit FolderWatch(const std::vector<const IndexedRun*>& todo) : todo_(todo) {
    for (const auto* r : todo) baseline_.push_back(r->folder.ends());
    finished_.assign(todo.size(), false);
  }
  //! Updates the progress; returns how many have ended.
  int poll(Progress& progress) {
    for (std::size_t i = 0; i < todo_.size(); ++i) {
      if (finished_[i] || todo_[i]->folder.ends() <= baseline_[i]) continue;
      const auto s = status_of(*todo_[i]);
      if (s.state != RunState::done) continue;
      finished_[i] = true;
      ++done_;
      if (s.failed()) ++failed_;
      progress.update(done_, failed_, label_of(*todo_[i], s));
    }
    progress.update(done_, failed_);
    return done_;
  }

 private:
  const std::vector<const IndexedRun*>& todo_;
  std::vector<int> baseline_;
  std::vector<bool> finished_;
  int done_ = 0;
  int failed_ = 0;
};

int run_local(const std::vector<const IndexedRun*>& todo, const BackendOptions& o,
              Progress& progress, const volatile int& stop_flag) {
  struct Worker {
    const IndexedRun* run;
    std::unique_ptr<ChildProcess> process;
  };
  std::vector<Worker> workers;
  std::size_t next = 0;
  int done = 0, failed = 0;
  while (next < todo.size() || !workers.empty()) {
    if (stop_flag) {
      for (auto& w : workers) w.process->terminate(10s);  // each records "stopped"
      return 130;
    }
    while (next < todo.size() && static_cast<int>(workers.size()) < o.jobs) {
      const IndexedRun* r = todo[next++];
      workers.push_back({r, std::make_unique<ChildProcess>(supervisor::ChildSpec{
                                "run-one " + r->id,
                                run_one_argv(o.exec, r->folder.dir().string()),
                                r->folder.dir() / "worker.log",
                                {},
                                {}})});
    }
    for (auto it = workers.begin(); it != workers.end();) {
      if (!it->process->poll()) {
        ++it;
        continue;
      }
      const auto s = status_of(*it->run);
      ++done;
      if (s.state != RunState::done || s.failed()) ++failed;
      progress.update(done, failed, label_of(*it->run, s));
      it = workers.erase(it);
    }
    progress.update(done, failed);
    std::this_thread::sleep_for(20ms);
  }
  return 0;
}

void write_todo(const fs::path& file, const std::vector<const IndexedRun*>& todo) {
  std::string text;
  for (const auto* r : todo) text += r->folder.dir().string() + "\n";
  write_file_atomically(file, text);
}

// Waits for `process` while showing progress from the folders.
int watch(ChildProcess* process, const std::vector<const IndexedRun*>& todo, Progress& progress,
          const volatile int& stop_flag, const std::function<bool()>& still_queued) {
  FolderWatch folders(todo);
  while (true) {
    const int done = folders.poll(progress);
    if (stop_flag) {
      if (process != nullptr) process->terminate(10s);
      return 130;
    }
    if (process != nullptr && process->poll()) {
      folders.poll(progress);
      return process->poll()->ok() ? 0 : 1;
    }
    if (process == nullptr && (done == static_cast<int>(todo.size()) || !still_queued())) {
      folders.poll(progress);
      return 0;
    }
    std::this_thread::sleep_for(process != nullptr ? 250ms : 500ms);
  }
}

int run_parallel(const CampaignDir& campaign, const std::vector<const IndexedRun*>& todo,
                 const BackendOptions& o, Progress& progress, const volatile int& stop_flag) {
  const fs::path todo_file = campaign.dir() / "todo.txt";
  write_todo(todo_file, todo);
  std::vector<std::string> argv = {"parallel", "--will-cite",
                                   "--jobs",   std::to_string(o.jobs),
                                   "--joblog", (campaign.dir() / "parallel.joblog").string()};
  if (!o.sshloginfile.empty()) {
    argv.insert(argv.end(), {"--sshloginfile", o.sshloginfile.string()});
  }
  for (const auto& a : run_one_argv(o.exec, "{}")) argv.push_back(a);
  argv.insert(argv.end(), {"::::", todo_file.string()});
  ChildProcess parallel({"parallel", argv, campaign.dir() / "parallel.log", {}, {}});
  return watch(&parallel, todo, progress, stop_flag, [] { return true; });
}

// Job ids of the campaign's array jobs still in the queue (squeue), empty without squeue.
std::vector<std::string> queued_jobs(const fs::path& jobs_file) {
  std::ifstream in(jobs_file);
  std::vector<std::string> ids;
  for (std::string id; std::getline(in, id);)
    if (!id.empty()) ids.push_back(id);
  if (ids.empty()) return {};
  std::string list;
  for (const auto& id : ids) {
    if (!list.empty()) list += ',';
    list += id;
  }
  const std::string command = "squeue -h -o %A -j " + list + " 2>/dev/null";
  std::vector<std::string> queued;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char line[128];
    while (std::fgets(line, sizeof line, p)) queued.emplace_back(line);
    ::pclose(p);
  }
  return queued;
}

std::string submit(const fs::path& script) {
  const std::string command = "sbatch --parsable " + quoted(script.string()) + " 2>&1";
  std::string out;
  FILE* p = ::popen(command.c_str(), "r");
  if (p == nullptr) throw std::runtime_error("cannot run sbatch");
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, p)) out += buffer;
  const int status = ::pclose(p);
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  if (status != 0) throw std::runtime_error("sbatch " + script.string() + " failed: " + out);
  return out.substr(0, out.find(';'));  // "ID" or "ID;cluster"
}

int run_slurm(const CampaignDir& campaign, const std::vector<const IndexedRun*>& todo,
              const BackendOptions& o, Progress& progress, const volatile int& stop_flag) {
  const fs::path dir = campaign.dir() / "slurm";
  fs::create_directories(dir);
  const fs::path jobs_file = dir / "jobs.txt";
  if (const auto queued = queued_jobs(jobs_file); !queued.empty()) {
    throw std::runtime_error("this campaign's Slurm jobs are still queued or running (" +
                             dir.string() + "/jobs.txt); wait, or scancel them first");
  }
  std::string jobs;
  const auto chunk = static_cast<std::size_t>(o.slurm.max_array_size);
  for (std::size_t first = 0, k = 0; first < todo.size(); first += chunk, ++k) {
    const std::vector<const IndexedRun*> part(
        todo.begin() + static_cast<long>(first),
        todo.begin() + static_cast<long>(std::min(todo.size(), first + chunk)));
    const fs::path todo_file = dir / ("todo-" + std::to_string(k) + ".txt");
    write_todo(todo_file, part);
    SlurmResources r = o.slurm;
    r.max_array_size = static_cast<int>(part.size());  // the array of this chunk
    const fs::path script = dir / ("campaign-" + std::to_string(k) + ".sbatch");
    write_file_atomically(
        script, sbatch_script("campaign-" + campaign.header().value("name", std::string("x")), r,
                              todo_file, dir, o.exec));
    const std::string id = submit(script);
    jobs += id + "\n";
    std::printf("campaign: submitted Slurm array job %s (%zu runs, %s)\n", id.c_str(), part.size(),
                script.c_str());
  }
  write_file_atomically(jobs_file, jobs);
  std::printf("campaign: `rig campaign status %s` shows the progress\n", campaign.dir().c_str());
  std::fflush(stdout);
  if (!o.wait) return 0;
  return watch(nullptr, todo, progress, stop_flag, [&] { return !queued_jobs(jobs_file).empty(); });
}

}  // namespace

std::vector<std::string> run_one_argv(const ExecOptions& exec, const std::string& run_dir) {
  std::vector<std::string> argv = {exec.rig_binary.string(), "campaign", "run-one", run_dir};
  if (!exec.models_dir.empty()) argv.insert(argv.end(), {"--models", exec.models_dir.string()});
  if (!exec.autonomy_binary.empty())
    argv.insert(argv.end(), {"--autonomy", exec.autonomy_binary.string()});
  return argv;
}

std::string sbatch_script(const std::string& job_name, const SlurmResources& r,
                          const fs::path& todo_file, const fs::path& output_dir,
                          const ExecOptions& exec) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by `rig campaign run --backend slurm`: one array task per run folder of\n"
    << "# " << todo_file.filename().string() << "; each task runs `rig campaign run-one`.\n"
    << "#SBATCH --job-name=" << job_name << "\n"
    << "#SBATCH --array=0-" << (r.max_array_size - 1)
    << (r.array_throttle > 0 ? std::string(1, '%').append(std::to_string(r.array_throttle))
                             : std::string())
    << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << r.cpus_per_task << "\n"
    << "#SBATCH --mem=" << r.mem_mb << "\n"
    << "#SBATCH --time=" << r.time_limit_min << "\n"
    << "#SBATCH --output=" << (output_dir / "task-%A_%a.out").string() << "\n";
  if (!r.partition.empty()) s << "#SBATCH --partition=" << r.partition << "\n";
  for (const auto& extra : r.extra_options) s << "#SBATCH " << extra << "\n";
  s << "set -euo pipefail\n"
    << "run_dir=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " << quoted(todo_file.string()) << ")\n"
    << "exec";
  for (const auto& a : run_one_argv(exec, "RUN_DIR"))
    s << " " << (a == "RUN_DIR" ? std::string("\"$run_dir\"") : quoted(a));
  s << "\n";
  return s.str();
}

int run_backend(const CampaignDir& campaign, const std::vector<const IndexedRun*>& todo,
                const BackendOptions& options, Progress& progress, const volatile int& stop_flag) {
  if (todo.empty()) return 0;
  if (options.backend == "local") return run_local(todo, options, progress, stop_flag);
  if (options.backend == "parallel")
    return run_parallel(campaign, todo, options, progress, stop_flag);
  if (options.backend == "slurm") return run_slurm(campaign, todo, options, progress, stop_flag);
  throw std::runtime_error("unknown backend '" + options.backend + "' (local, parallel, slurm)");
}

}  // namespace rig::campaign
