// `rig campaign run` end to end with the real engines: GNU parallel, a
// one-node Slurm cluster started here from Debian's munge and slurm-wlm
// packages (skipped, saying so, where they are not installed), and the local
// pool killed with SIGKILL midway and resumed. Each checks the report against
// the runs' own files. The runs are fc_validation cut to 2 s in lockstep (about 1 s each).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "campaign_test_support.hpp"
#include "rig/supervisor/child_process.hpp"

namespace {

using namespace campaign_test;
using namespace std::chrono_literals;
using rig::supervisor::ChildProcess;

// Six runs: three plain, two with a sampled FC-line latency, one expecting a
// landing it cannot have (a bench does not fly): the report must fail it.
const std::string kCampaign = R"(name: ci_six
description: six short runs for the backend tests
seed: 1
slurm: {cpus_per_task: 1, mem_mb: 256, time_limit_min: 5, array_throttle: 3}
defaults:
  # No autonomy, 2 s in lockstep, tiny cameras: about a second each.
  scenario: fc_validation
  clock: lockstep
  camera_scale: 0.1
  time_limit_s: 2
  overrides: {reply_timeout_s: 0.01}
  expect: completed
entries:
  - name: bench
    seeds: [1, 2, 3]
  - name: latency
    seeds: [1]
    samples: 2
    fault_sets:
      - name: fc_latency
        faults:
          - {device: mav1/fc, kind: serial_latency, at_s: 0.2, latency_s: {uniform: [0.01, 0.05]}}
  - name: impossible
    seeds: [4]
    expect: landed
)";

nlohmann::json read_json(const fs::path& file) {
  return nlohmann::json::parse(read_text(file));
}

int lines_starting(const fs::path& file, const std::string& word) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);)
    if (line.rfind(word + " ", 0) == 0) ++n;
  return n;
}

std::vector<std::string> rig_campaign(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {(kBinary / "bin/rig").string(), "campaign"};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

int run_to_end(const std::vector<std::string>& argv, const fs::path& log,
               std::chrono::seconds limit) {
  ChildProcess p({"rig campaign", argv, log, {}, {}});
  const auto status = p.wait_for(limit);
  EXPECT_TRUE(status) << "did not finish in time; " << read_text(log);
  return status && status->exited ? status->code : -1;
}

// The report against the run folders: every run done once, pass/fail recomputed from each
// result.json and the expectation campaign.json gives it.
void expect_report_matches_runs(const fs::path& dir) {
  const auto index = read_json(dir / "campaign.json");
  ASSERT_EQ(index["runs"].size(), 6u);
  int passed = 0, failed = 0;
  for (const auto& run : index["runs"]) {
    const fs::path folder = dir / "runs" / run["id"].get<std::string>();
    ASSERT_TRUE(fs::exists(folder / "result.json")) << folder;
    ASSERT_TRUE(fs::exists(folder / "run.json")) << folder;
    EXPECT_EQ(lines_starting(folder / "attempts.log", "end"), 1) << folder;
    const auto result = read_json(folder / "result.json");
    EXPECT_EQ(result["seed"], run["seed"]);
    const bool ok = result["outcome"] == run["expect"];
    (ok ? passed : failed)++;
  }
  EXPECT_EQ(passed, 5);
  EXPECT_EQ(failed, 1);
  const auto summary = read_json(dir / "report/summary.json");
  EXPECT_EQ(summary["done"], 6);
  EXPECT_EQ(summary["passed"], passed);
  EXPECT_EQ(summary["failed"], failed);
  const std::string junit = read_text(dir / "report/junit.xml");
  EXPECT_THAT(junit, ::testing::HasSubstr("tests=\"6\" failures=\"1\""));
  const std::string md = read_text(dir / "report/report.md");
  EXPECT_THAT(md, ::testing::HasSubstr("expected landed, got completed"));
  EXPECT_THAT(md, ::testing::HasSubstr("/bin/rig run " + (dir / "runs").string()));
  EXPECT_TRUE(fs::exists(dir / "report/pass_rates.png"));
  // The same, recomputed in Python by scripts/campaign_check (hashes, limits, Wilson too).
  const std::string check = (kSource / "scripts/campaign_check").string() + " '" + dir.string() +
                            "' > '" + dir.string() + "/check.log' 2>&1";
  EXPECT_EQ(std::system(check.c_str()), 0) << read_text(dir / "check.log");
  EXPECT_TRUE(fs::exists(dir / "report/report.html"));
}

bool have(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

TEST(CampaignBackends, GnuParallelRunsTheCampaign) {
  if (!have("parallel"))
    GTEST_SKIP() << "GNU parallel is not installed (scripts/setup installs it)";
  const fs::path base = fresh_dir("parallel");
  const fs::path file = write_text(base / "ci_six.yaml", kCampaign);
  const int code = run_to_end(rig_campaign({"run", file.string(), "--out", (base / "c").string(),
                                            "--backend", "parallel", "--jobs", "2"}),
                              base / "campaign.log", 240s);
  EXPECT_EQ(code, 1) << "one expectation fails; " << read_text(base / "campaign.log");
  expect_report_matches_runs(base / "c");
  // GNU parallel's own job log has one line per run (and its header).
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(
                           *std::make_unique<std::ifstream>(base / "c/parallel.joblog")),
                       std::istreambuf_iterator<char>(), '\n'),
            7);
  // Again: every run is done and skipped; --retry-failed would run the failed one again.
  const fs::path c = base / "c";
  EXPECT_EQ(run_to_end(rig_campaign({"run", file.string(), "--out", c.string(), "--backend",
                                     "parallel", "--no-report"}),
                       base / "again.log", 60s),
            1);
  EXPECT_THAT(read_text(base / "again.log"), ::testing::HasSubstr("6 runs, 6 done, 0 to run"));
  EXPECT_EQ(run_to_end(rig_campaign({"run", file.string(), "--out", c.string(), "--retry-failed",
                                     "--dry-run"}),
                       base / "retry.log", 60s),
            0);
  EXPECT_THAT(read_text(base / "retry.log"), ::testing::HasSubstr("6 runs, 1 to run"));
  expect_report_matches_runs(c);  // still one end per run
}

// A free TCP port on loopback (bound, read back, released).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::close(fd);
  return ntohs(a.sin_port);
}

std::string which(const std::string& program) {
  for (const char* dir : {"/usr/sbin/", "/usr/bin/", "/sbin/", "/bin/"})
    if (fs::exists(std::string(dir) + program)) return std::string(dir) + program;
  return "";
}

// munged + slurmctld + slurmd for localhost, configured in `dir`, stopped at the end.
class OneNodeSlurm {
 public:
  explicit OneNodeSlurm(const fs::path& dir) : dir_(dir) {}
  ~OneNodeSlurm() { stop(); }

  //! Empty when the cluster is up, else what went wrong.
  std::string start() {
    std::vector<char> key(1024);
    std::mt19937 bytes(static_cast<unsigned>(::getpid()));
    for (auto& b : key) b = static_cast<char>(bytes());
    fs::create_directories(dir_ / "munge");
    std::ofstream(dir_ / "munge/munge.key", std::ios::binary).write(key.data(), 1024);
    fs::permissions(dir_ / "munge", fs::perms::owner_all);
    fs::permissions(dir_ / "munge/munge.key", fs::perms::owner_read);
    const std::string m = (dir_ / "munge").string();
    if (!sh(which("munged") + " --force --socket=" + m + "/sock --key-file=" + m +
            "/munge.key --pid-file=" + m + "/pid --log-file=" + m + "/log --seed-file=" + m +
            "/seed"))
      return "munged did not start: " + read_text(dir_ / "munge/log");
    write_config();
    ::setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
    if (!sh(which("slurmctld") + " -f " + (dir_ / "slurm.conf").string()))
      return "slurmctld did not start: " + read_text(dir_ / "slurmctld.log");
    if (!sh(which("slurmd") + " -f " + (dir_ / "slurm.conf").string() + " -N localhost"))
      return "slurmd did not start: " + read_text(dir_ / "slurmd.log");
    for (int i = 0; i < 60; ++i) {
      if (std::system("sinfo -h -o %T 2>/dev/null | grep -q idle") == 0) return "";
      std::this_thread::sleep_for(500ms);
    }
    return "the node did not become idle: " + read_text(dir_ / "slurmctld.log");
  }

  void stop() {
    for (const char* pid_file : {"slurmd.pid", "slurmctld.pid", "munge/pid"}) {
      const std::string pid = read_text(dir_ / pid_file);
      if (pid.empty()) continue;
      const pid_t p = std::stoi(pid);
      ::kill(p, SIGTERM);
      for (int i = 0; i < 100 && ::kill(p, 0) == 0; ++i) std::this_thread::sleep_for(100ms);
      fs::remove(dir_ / pid_file);
    }
    ::unsetenv("SLURM_CONF");
  }

 private:
  static bool sh(const std::string& command) { return std::system(command.c_str()) == 0; }

  void write_config() {
    const std::string d = dir_.string();
    for (const char* sub : {"state", "spool"}) fs::create_directories(dir_ / sub);
    std::ofstream(dir_ / "slurm.conf")
        << "ClusterName=hilrigtest\nSlurmctldHost=localhost(127.0.0.1)\n"
        << "SlurmctldPort=" << free_port() << "\nSlurmdPort=" << free_port() << "\n"
        << "SlurmUser=root\nSlurmdUser=root\nAuthType=auth/munge\nCredType=cred/munge\n"
        << "AuthInfo=socket=" << d << "/munge/sock\n"
        << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
        << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
        << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d << "/slurmd.log\n"
        << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
        << "SchedulerType=sched/builtin\nSelectType=select/"
           "cons_tres\nSelectTypeParameters=CR_Core\n"
        << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
        << "MpiDefault=none\nReturnToService=2\nSlurmdParameters=config_overrides\n"
        // Six CPUs on a 2-core machine (config_overrides): the runs mostly wait on each other.
        << "NodeName=localhost NodeAddr=127.0.0.1 CPUs=6 RealMemory=2000 State=UNKNOWN\n"
        << "PartitionName=hilrig Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
  }

  fs::path dir_;
};

TEST(CampaignBackends, ASlurmJobArrayRunsTheCampaign) {
  for (const char* p : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo"}) {
    if (which(p).empty())
      GTEST_SKIP() << p << " is not installed (scripts/setup installs munge, slurmctld, slurmd, "
                   << "slurm-client); the Slurm backend is not tested here";
  }
  // A short folder name: munge's socket path must fit a sockaddr_un.
  const fs::path base = "/tmp/hilrig-slurm-" + std::to_string(::getpid());
  fs::remove_all(base);
  fs::create_directories(base);
  OneNodeSlurm cluster(base / "cluster");
  const std::string problem = cluster.start();
  ASSERT_EQ(problem, "");
  const fs::path file = write_text(base / "ci_six.yaml", kCampaign);
  ChildProcess campaign({"rig campaign",
                         rig_campaign({"run", file.string(), "--out", (base / "c").string(),
                                       "--backend", "slurm", "--wait"}),
                         base / "campaign.log",
                         {},
                         {}});
  // `status` while the array runs reads the same folders.
  for (int i = 0; i < 200 && !fs::exists(base / "c/slurm/jobs.txt"); ++i)
    std::this_thread::sleep_for(50ms);
  EXPECT_EQ(run_to_end(rig_campaign({"status", (base / "c").string()}), base / "status.log", 30s),
            0);
  EXPECT_THAT(read_text(base / "status.log"), ::testing::HasSubstr("  all "));
  const auto status = campaign.wait_for(300s);
  ASSERT_TRUE(status) << read_text(base / "campaign.log");
  EXPECT_EQ(status->code, 1) << "one expectation fails; " << read_text(base / "campaign.log");
  expect_report_matches_runs(base / "c");
  // One array job of six tasks, throttled to three at once, each with its output file.
  const std::string script = read_text(base / "c/slurm/campaign-0.sbatch");
  EXPECT_THAT(script, ::testing::HasSubstr("#SBATCH --array=0-5%3\n"));
  EXPECT_THAT(script, ::testing::HasSubstr("#SBATCH --mem=256\n"));
  int outputs = 0;
  for (const auto& e : fs::directory_iterator(base / "c/slurm"))
    outputs += e.path().filename().string().rfind("task-", 0) == 0 ? 1 : 0;
  EXPECT_EQ(outputs, 6);
  cluster.stop();
  fs::remove_all(base);
}

// Processes whose command line mentions `text` (the campaign's folder): its workers and rigs.
std::vector<pid_t> processes_mentioning(const std::string& text) {
  std::vector<pid_t> pids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_text(e.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(text) != std::string::npos) pids.push_back(std::stoi(name));
  }
  return pids;
}

TEST(CampaignBackends, ACampaignKilledMidwayResumesWithNoRunLostOrDoneTwice) {
  const fs::path base = fresh_dir("sigkill");
  const fs::path file = write_text(base / "ci_six.yaml", kCampaign);
  const fs::path dir = base / "c";
  auto campaign = std::make_unique<ChildProcess>(rig::supervisor::ChildSpec{
      "rig campaign",
      rig_campaign({"run", file.string(), "--out", dir.string(), "--jobs", "2"}),
      base / "first.log",
      {},
      {}});
  // Kill once two runs are done and another is under way.
  std::map<std::string, int> starts_before;
  for (int i = 0; i < 1200; ++i) {
    int done = 0, running = 0;
    if (fs::exists(dir / "runs")) {
      for (const auto& e : fs::directory_iterator(dir / "runs")) {
        const bool ended = fs::exists(e.path() / "run.json");
        done += ended ? 1 : 0;
        running += !ended && lines_starting(e.path() / "attempts.log", "start") > 0 ? 1 : 0;
      }
    }
    if (done >= 2 && running >= 1) break;
    std::this_thread::sleep_for(50ms);
  }
  ::kill(-campaign->pid(), SIGKILL);  // rig campaign's process group ...
  for (const pid_t p : processes_mentioning(dir.string()))
    ::kill(p, SIGKILL);  // ... and its workers
  campaign->wait_for(5s);
  campaign.reset();
  for (int i = 0; i < 100 && !processes_mentioning(dir.string()).empty(); ++i)
    std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(processes_mentioning(dir.string()).empty()) << "workers outlived the kill";
  int interrupted = 0;
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    const std::string id = e.path().filename().string();
    if (fs::exists(e.path() / "run.json"))
      starts_before[id] = lines_starting(e.path() / "attempts.log", "start");
    else
      interrupted += lines_starting(e.path() / "attempts.log", "start") > 0 ? 1 : 0;
  }
  ASSERT_GE(starts_before.size(), 2u);
  EXPECT_GE(interrupted, 1) << "the kill came between runs; the test did not test a kill midway";
  EXPECT_LT(starts_before.size(), 6u);

  // A kill after the rig opened its recording leaves run.mcap behind (how soon
  // depends on the moment): make sure every interrupted folder holds one.
  const fs::path done_mcap = dir / "runs" / starts_before.begin()->first / "run.mcap";
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    const bool interrupted_here = !fs::exists(e.path() / "run.json") &&
                                  lines_starting(e.path() / "attempts.log", "start") > 0;
    if (interrupted_here && !fs::exists(e.path() / "run.mcap"))
      fs::copy_file(done_mcap, e.path() / "run.mcap");
  }

  const int code =
      run_to_end(rig_campaign({"run", file.string(), "--out", dir.string(), "--jobs", "2"}),
                 base / "resume.log", 240s);
  EXPECT_EQ(code, 1) << read_text(base / "resume.log");
  expect_report_matches_runs(dir);  // every run ended exactly once
  for (const auto& [id, starts] : starts_before)
    EXPECT_EQ(lines_starting(dir / "runs" / id / "attempts.log", "start"), starts)
        << id << " was done before the kill and must not run again";
  // The resumed attempt replaces what the interrupted one left and ends with a
  // result: the run is not lost to `rig run` refusing a folder that holds a run.
  for (const auto& e : fs::directory_iterator(dir / "runs")) {
    EXPECT_TRUE(fs::exists(e.path() / "result.json"))
        << e.path().filename() << ": " << read_text(e.path() / "rig.log");
  }
}

}  // namespace
