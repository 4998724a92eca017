// Resume bookkeeping of run folders, with a stand-in for `rig run` (a shell
// script written here that leaves a result.json as rig does): what counts as
// done, interrupted or pending, and what a resume would run again.
#include "rig/campaign/run_folder.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "campaign_test_support.hpp"
#include "rig/campaign/backends.hpp"
#include "rig/campaign/campaign_dir.hpp"

namespace {

using namespace campaign_test;
using rig::campaign::RunFolder;
using rig::campaign::RunSpec;
using rig::campaign::RunState;

// `FAKE run SCENARIO --seed N --camera-scale S --out DIR --plot-script ''`: writes DIR/result.json
// with the seed, an outcome taken from the scenario's "outcome:" line, and a trajectory; a
// scenario with "outcome: none" ends with exit code 2 and no result.
fs::path fake_rig(const fs::path& dir) {
  const fs::path file = write_text(dir / "fake_rig", R"(#!/bin/bash
scenario=$2; seed=$4; out=$8
outcome=$(sed -n 's/^outcome: //p' "$scenario")
[ "$outcome" = none ] && exit 2
mkdir -p "$out/series"
printf 't_s,body,kind,p_x_m,p_y_m,p_z_m,yaw_rad\n0,mav1,mav,0,0,0,0\n1,mav1,mav,0,0,21.5,0\n1,target1,target,0,0,30,0\n' > "$out/series/trajectories.csv"
printf '{"outcome": "%s", "seed": %s, "scenario": "x"}\n' "$outcome" "$seed" > "$out/result.json"
[ "$outcome" = landed ] || exit 1
)");
  fs::permissions(file, fs::perms::owner_all);
  return file;
}

RunSpec spec_with(const std::string& outcome, std::uint64_t seed = 1) {
  RunSpec r;
  r.scenario_yaml = "name: x\noutcome: " + outcome + "\n";
  r.seed = seed;
  r.clock = "lockstep";
  r.camera_scale = 0.5;
  r.entry = "e";
  r.scenario = "x";
  r.expect = rig::campaign::Expectation::landed;
  return r;
}

TEST(RunFolder, AnExecutedRunIsDoneWithOneStartAndOneEnd) {
  const fs::path base = fresh_dir("exec");
  const RunSpec spec = spec_with("landed", 4);
  const RunFolder folder(base / spec.id());
  folder.prepare(spec);
  EXPECT_EQ(folder.state(), RunState::pending);
  EXPECT_EQ(folder.execute({fake_rig(base), {}, {}}), 0);
  EXPECT_EQ(folder.state(), RunState::done);
  EXPECT_EQ(folder.starts(), 1);
  EXPECT_EQ(folder.ends(), 1);
  const auto rec = folder.record();
  ASSERT_TRUE(rec);
  EXPECT_EQ((*rec)["exit_code"], 0);
  EXPECT_EQ((*rec)["result"], true);
  EXPECT_DOUBLE_EQ((*rec)["max_height_m"].get<double>(), 21.5) << "MAV rows only";
  EXPECT_EQ(folder.result()->at("seed"), 4);
  // The reproducing command names the run's scenario, seed and camera scale.
  EXPECT_EQ(folder.reproduce_command("/opt/rig", "out"),
            "/opt/rig run " + (base / spec.id() / "scenario.yaml").string() +
                " --seed 4 --camera-scale 0.5 --out out");
}

TEST(RunFolder, ARigWithoutResultIsDoneAndFailed) {
  const fs::path base = fresh_dir("noresult");
  const RunSpec spec = spec_with("none");
  const RunFolder folder(base / spec.id());
  folder.prepare(spec);
  EXPECT_EQ(folder.execute({fake_rig(base), {}, {}}), 2);
  EXPECT_EQ(folder.state(), RunState::done);
  rig::campaign::IndexedRun run{spec.id(), spec, folder};
  const auto s = rig::campaign::status_of(run);
  EXPECT_TRUE(s.failed());
  EXPECT_EQ(s.verdict->outcome, "no result");
}

TEST(RunFolder, InterruptedAndInconsistentFoldersRunAgain) {
  const fs::path base = fresh_dir("resume");
  const RunSpec spec = spec_with("landed");
  const RunFolder folder(base / spec.id());
  folder.prepare(spec);
  // Killed after the start line: interrupted.
  write_text(folder.dir() / "attempts.log", "start 2026-01-01T00:00:00Z host 1\n");
  EXPECT_EQ(folder.state(), RunState::interrupted);
  // Killed after rig wrote result.json but before run.json: still interrupted.
  write_text(folder.dir() / "result.json", R"({"outcome": "landed", "seed": 1})");
  EXPECT_EQ(folder.state(), RunState::interrupted);
  // run.json says there was a result, but result.json is gone or for another seed: not done.
  write_text(folder.dir() / "run.json", R"({"result": true, "exit_code": 0})");
  EXPECT_EQ(folder.state(), RunState::done);
  write_text(folder.dir() / "result.json", R"({"outcome": "landed", "seed": 2})");
  EXPECT_EQ(folder.state(), RunState::interrupted);
  fs::remove(folder.dir() / "result.json");
  EXPECT_EQ(folder.state(), RunState::interrupted);
  write_text(folder.dir() / "result.json", R"({"outcome": "lan)");  // cut short
  EXPECT_EQ(folder.state(), RunState::interrupted);
  // A rerun replaces both files and appends its own lines.
  EXPECT_EQ(folder.execute({fake_rig(base), {}, {}}), 0);
  EXPECT_EQ(folder.state(), RunState::done);
  EXPECT_EQ(folder.starts(), 2);
  EXPECT_EQ(folder.ends(), 1);
}

TEST(RunFolder, AFolderHoldingAnotherSpecificationIsRefused) {
  const fs::path base = fresh_dir("collision");
  const RunSpec a = spec_with("landed", 1);
  const RunFolder folder(base / a.id());
  folder.prepare(a);
  folder.prepare(a);  // the same again: fine
  EXPECT_THROW(folder.prepare(spec_with("landed", 2)), std::runtime_error);
}

TEST(CampaignDir, ARewriteKeepsTheRunsDoneAndTheResumeRunsTheRest) {
  const fs::path base = fresh_dir("dir");
  const fs::path file = write_text(base / "c.yaml", "name: c\n");
  rig::campaign::CampaignFile campaign;
  campaign.name = "c";
  campaign.file = file;
  const std::vector<RunSpec> specs = {spec_with("landed", 1), spec_with("timeout", 2),
                                      spec_with("landed", 3)};
  const rig::campaign::CampaignDir dir(base / "campaign");
  dir.write(campaign, specs);
  auto runs = dir.runs();
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[1].id, specs[1].id());
  runs[0].folder.execute({fake_rig(base), {}, {}});
  runs[1].folder.execute({fake_rig(base), {}, {}});
  dir.write(campaign, specs);  // `rig campaign run` again
  runs = dir.runs();
  std::vector<rig::campaign::RunStatus> statuses;
  for (const auto& r : runs) statuses.push_back(rig::campaign::status_of(r));
  const auto c = rig::campaign::count(statuses);
  EXPECT_EQ(c.done, 2);
  EXPECT_EQ(c.passed, 1);
  EXPECT_EQ(c.failed, 1);  // timeout, expected landed
  EXPECT_EQ(c.pending, 1);
  EXPECT_EQ(runs[0].folder.starts(), 1) << "a rewrite does not touch the runs";
}

}  // namespace

namespace {

// The array task's script, run by bash as Slurm would run it (SLURM_ARRAY_TASK_ID set), with
// a stand-in rig that records its arguments; paths with spaces and quotes survive.
TEST(SbatchScript, EachArrayTaskRunsItsLineOfTheRunList) {
  const fs::path base = fresh_dir("sbatch it's");
  write_text(base / "todo.txt",
             (base / "runs/a b").string() + "\n" + (base / "runs/c'd").string() + "\n");
  const fs::path rig = write_text(
      base / "fake rig", "#!/bin/bash\nprintf '%s\\n' \"$@\" > \"$(dirname \"$0\")/args.txt\"\n");
  fs::permissions(rig, fs::perms::owner_all);
  rig::campaign::SlurmResources r;
  r.max_array_size = 2;
  r.array_throttle = 4;
  r.partition = "short";
  r.extra_options = {"--account=hilrig"};
  const std::string script = rig::campaign::sbatch_script(
      "campaign-x", r, base / "todo.txt", base / "slurm", {rig, base / "models", {}});
  EXPECT_THAT(script, ::testing::HasSubstr("#SBATCH --array=0-1%4\n"));
  EXPECT_THAT(script, ::testing::HasSubstr(
                          "#SBATCH --cpus-per-task=2\n#SBATCH --mem=2048\n#SBATCH --time=30\n"));
  EXPECT_THAT(script,
              ::testing::HasSubstr("#SBATCH --partition=short\n#SBATCH --account=hilrig\n"));
  write_text(base / "task.sbatch", script);
  const std::string run = "SLURM_ARRAY_TASK_ID=1 bash '" + (base / "task.sbatch").string() + "'";
  // The test's own folder name has a quote: the command above would break on it, so go there.
  ASSERT_EQ(std::system(
                ("cd \"" + base.string() + "\" && SLURM_ARRAY_TASK_ID=1 bash task.sbatch").c_str()),
            0)
      << run;
  EXPECT_EQ(read_text(base / "args.txt"), "campaign\nrun-one\n" + (base / "runs/c'd").string() +
                                              "\n--models\n" + (base / "models").string() + "\n");
}

}  // namespace
