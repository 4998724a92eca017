// `rig run` of the Challenge 3 treasure hunt, first without the autonomy (the rig
// alone, as for an external onboard PC): the scenario with a short time limit runs in lockstep to
// its end and result.json carries the treasure-hunt judge's score: the layout the seed picks, the
// 16 objects all still on the field, nothing picked, the points table, and the outcome time_limit
// (exit code 1: the goal, every disk delivered, was not met); the series and the top view show the
// arena's objects; run.mcap has the payload at the truth rate, the MAV standing with its rod on the
// sand and the LIDAR seeing it, every message fitting its schema in the independent reader. Then
// with the unmodified autonomy flying the mission for two minutes: disks picked and in the box by
// the judge's physics, nothing crashed, the ceiling never reached.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "node_reader.hpp"  // the independent reader, @mcap/core with Ajv (tests/rig_record)
#include "rig/record/mcap_reader.hpp"
#include "rig/supervisor/child_process.hpp"
#include "scenario_run.hpp"  // kSource, kBinary, read_text

namespace {

using namespace hilrig_test;
using namespace std::chrono_literals;
using rig::supervisor::ChildProcess;
// The scenario as written, but a `limit_s`-second trial (and without the autonomy
// unless `autonomy`).
fs::path short_scenario(const fs::path& dir, int limit_s, bool autonomy = false) {
  std::string text = read_text(kSource / "models/scenarios/c3_treasure_hunt_1mav.yaml");
  const std::string from = "time_limit_s: {value: 1200,";
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, from.size(), "time_limit_s: {value: " + std::to_string(limit_s) + ",");
  const std::string start = "start_autonomy: true";
  const auto s_at = text.find(start);
  EXPECT_NE(s_at, std::string::npos);
  if (!autonomy) text.replace(s_at, start.size(), "start_autonomy: false");
  const fs::path file = dir / "c3_short.yaml";
  std::ofstream(file) << text;
  return file;
}

TEST(TreasureHuntRun, RunsToItsTimeLimitAndScoresTheArena) {
  const fs::path dir = fs::temp_directory_path() / ("hilrig-c3-run-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "run";
  const int limit_s = 6, seed = 3;
  ChildProcess rig(
      {.name = "rig",
       .argv = {(kBinary / "bin/rig").string(), "run", short_scenario(dir, limit_s).string(),
                "--seed", std::to_string(seed), "--camera-scale", "0.5", "--out", out.string()},
       .log_path = (dir / "rig.log").string()});
  const auto status = rig.wait_for(300s);
  ASSERT_TRUE(status) << "rig run did not finish; " << read_text(dir / "rig.log");
  EXPECT_EQ(status->code, 1) << read_text(dir / "rig.log");
  std::ifstream in(out / "result.json");
  ASSERT_TRUE(in) << read_text(dir / "rig.log");
  const auto result = nlohmann::json::parse(in);
  EXPECT_EQ(result["outcome"], "time_limit") << result.dump(2);
  EXPECT_NEAR(result["sim_time_s"].get<double>(), limit_s, 0.05);
  EXPECT_EQ(result["missed_deadlines"], 0) << "no autonomy was started, none was waited for";
  const auto& hunt = result["treasure_hunt"];
  ASSERT_TRUE(hunt.is_object()) << result.dump(2);
  EXPECT_EQ(hunt["layout"], seed);  // seeds 1..6 pick layouts 1..6
  EXPECT_EQ(hunt["objects"], 16);
  EXPECT_EQ(hunt["delivered"], 0);
  EXPECT_EQ(hunt["points"], 0.0);
  EXPECT_GT(hunt["max_points"].get<double>(), 16.0);  // every disk is worth at least a point
  for (const char* key : {"objects_picked", "picks", "failed_picks", "dropped_outside", "lost",
                          "collisions", "ceiling_violations"})
    EXPECT_EQ(hunt[key], 0) << key;
  EXPECT_TRUE(hunt["t_all_delivered_s"].is_null());
  EXPECT_EQ(hunt["time_limit_s"], limit_s);
  ASSERT_EQ(hunt["disks"].size(), 16u);
  int moving = 0;
  for (const auto& d : hunt["disks"]) {
    EXPECT_EQ(d["place"], "field") << d.dump();
    moving += d["moving"].get<bool>();
  }
  EXPECT_EQ(moving, 3);
  EXPECT_TRUE(result["vehicles"]["mav1"].contains("payload"));
  // The top view's treasure hunt: the zones, the box, the bases' circles and the disks.
  const std::string arena = read_text(out / "series/arena.csv");
  for (const char* shape : {"start_zone,", "drop_zone,", "drop_box,", "moving_base_3,",
                            "orange_object_1,", "disks_start_red,", "disks_end_yellow,"})
    EXPECT_NE(arena.find(std::string("\n") + shape), std::string::npos) << shape;
  EXPECT_TRUE(fs::exists(out / "top_view.png")) << read_text(out / "logs/plot.log");

  const auto mcap = rig::record::read_mcap_indexed(rig::record::read_file_bytes(out / "run.mcap"));
  EXPECT_TRUE(mcap.errors.empty());
  const auto counts = mcap.counts_by_topic();
  ASSERT_TRUE(counts.contains("/payload/mav1"));
  EXPECT_NEAR(static_cast<double>(counts.at("/payload/mav1")), limit_s * 50.0, 2.0);  // 50 Hz
  for (const auto& m : mcap.messages) {
    if (mcap.channels.at(m.channel_id).topic != "/payload/mav1" || m.log_time_ns < 1'000'000'000)
      continue;
    const auto p = nlohmann::json::parse(m.data);
    EXPECT_FALSE(p["magnet_on"]);
    EXPECT_FALSE(p["holding"]);
    EXPECT_TRUE(p["rod_switch_closed"]) << "standing: the rod rests on the sand";
    EXPECT_TRUE(p["lidar_return"]);
    EXPECT_GT(p["status_sent"].get<int>(), 0);
  }
  // Every message, /payload/mav1's too, fits its channel's schema (checked by Ajv).
  const auto reader = rig::record::testing::install_node_reader();
  ASSERT_FALSE(HasFailure()) << "the independent reader is not installed";
  const auto r =
      rig::record::testing::run_node_reader(reader, {"indexed", (out / "run.mcap").string()});
  ASSERT_EQ(r.exit_code, 0) << r.json.dump();
  EXPECT_EQ(r.json["schemaViolations"], 0) << r.json["firstViolations"].dump(2);
  EXPECT_EQ(r.json["countsByTopic"]["/payload/mav1"], counts.at("/payload/mav1"));
  fs::remove_all(dir);
}

TEST(TreasureHuntRun, TheAutonomyPicksDisksAndDeliversThem) {
  const fs::path dir = fs::temp_directory_path() / ("hilrig-c3-hunt-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "run";
  const int limit_s = 120, seed = 1;
  ChildProcess rig(
      {.name = "rig",
       .argv = {(kBinary / "bin/rig").string(), "run", short_scenario(dir, limit_s, true).string(),
                "--seed", std::to_string(seed), "--camera-scale", "0.5", "--out", out.string(),
                "--autonomy", (kBinary / "bin/autonomy").string()},
       .log_path = (dir / "rig.log").string()});
  const auto status = rig.wait_for(600s);
  ASSERT_TRUE(status) << "rig run did not finish; " << read_text(dir / "rig.log");
  std::ifstream in(out / "result.json");
  ASSERT_TRUE(in) << read_text(dir / "rig.log");
  const auto result = nlohmann::json::parse(in);
  const std::string autonomy_log = read_text(out / "logs/autonomy-mav1.log");
  EXPECT_EQ(result["outcome"], "time_limit") << result["detail"] << autonomy_log;
  const auto& hunt = result["treasure_hunt"];
  // The judge's own account: disks at rest in the drop zone or its box. (Into the box
  // itself the releases still miss by 0.4-0.7 m: docs/treasure-hunt-mission.md.)
  EXPECT_GE(hunt["delivered"].get<int>(), 1) << hunt.dump(2) << autonomy_log;
  EXPECT_GE(hunt["points"].get<double>(), 0.5);
  EXPECT_EQ(hunt["collisions"], 0);
  EXPECT_EQ(hunt["ceiling_violations"], 0);
  EXPECT_LT(hunt["max_height_m"].get<double>(), 10.0);  // 8 m transfers, nothing climbing away
  EXPECT_EQ(hunt["dropped_outside"], 0);
  EXPECT_EQ(result["missed_deadlines"], 0);
  EXPECT_NE(autonomy_log.find("picked"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
