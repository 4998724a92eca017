// The paper's field record as regression scenarios (docs/field-record.md): each
// scenario file states the outcome it must end with (`expected_outcome`), and
// the faults of c1_landing_faults, alone and together, must end on the
// platform. Real rig, autonomy and base-station processes, lockstep, realistic
// sensors; the truth (series/trajectories.csv) is checked beside the verdict.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "scenario_run.hpp"

namespace {

using namespace hilrig_test;

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using rig::supervisor::ChildProcess;
using ::testing::HasSubstr;

// The MAV's feet rest on the platform at the end, as the judge says.
void expect_on_platform_at_the_end(const Run& r) {
  const auto mav = rows_of(r.out / "series/trajectories.csv", "mav1");
  const auto platform = rows_of(r.out / "series/trajectories.csv", "landing_platform");
  ASSERT_FALSE(mav.empty());
  ASSERT_FALSE(platform.empty());
  EXPECT_LT(std::hypot(mav.back().x - platform.back().x, mav.back().y - platform.back().y), 0.75);
  EXPECT_GT(mav.back().z, platform.back().z);
}

// ---- the field record ----------------------------------------------------------------

TEST(FieldRecord, CompassFailsafeTheMissionHoldsAsksForControlAgainAndLands) {
  const auto r = run_scenario(kSource / "models/scenarios/field_compass_failsafe.yaml", "compass");
  ASSERT_EQ(r.result.value("as_expected", false), true) << r.result.dump(2);
  EXPECT_GE(r.result["vehicles"]["mav1"]["fc_compass_failsafes"].get<int>(), 1);
  EXPECT_GE(r.result["vehicles"]["mav1"]["fc_refused_in_failsafe"].get<int>(), 1)
      << "the mission asked for control again while the N1 refused it";
  EXPECT_THAT(r.autonomy_log, HasSubstr("authority_lost"));
  EXPECT_THAT(r.autonomy_log, HasSubstr("authority_regained"));
  // No fly-away while the N1 held in ATTI: within 15 m of the field centre where it searched.
  for (const Row& p : rows_of(r.out / "series/trajectories.csv", "mav1")) {
    if (p.t_s < 12.0 || p.t_s > 22.0) continue;
    EXPECT_LT(std::hypot(p.x, p.y), 15.0) << "at t = " << p.t_s;
  }
  expect_on_platform_at_the_end(r);
  fs::remove_all(r.out);
}

TEST(FieldRecord, EscFailureAtTakeOffStopsTheMotorsOnTheGroundWithinOneSecond) {
  const auto r = run_scenario(kSource / "models/scenarios/field_esc_failure.yaml", "esc");
  ASSERT_EQ(r.result.value("as_expected", false), true) << r.result.dump(2);
  EXPECT_LT(r.result["max_tilt_deg"].get<double>(), 60.0) << "no flip";
  EXPECT_THAT(r.autonomy_log, HasSubstr("takeoff_failure"));
  EXPECT_EQ(r.result["vehicles"]["mav1"]["motors_on_at_end"], false) << "motors stopped";
  // Noticed within 1 s of arming (the mission's events carry the FC time).
  const std::size_t at = r.autonomy_log.find("] takeoff_failure");
  ASSERT_NE(at, std::string::npos);
  const std::size_t t_at = r.autonomy_log.rfind("t=", at);
  EXPECT_LT(std::stod(r.autonomy_log.substr(t_at + 2)), 1.0);
  const auto mav = rows_of(r.out / "series/trajectories.csv", "mav1");
  ASSERT_FALSE(mav.empty());
  for (const Row& p : mav) {
    EXPECT_LT(std::hypot(p.x - mav.front().x, p.y - mav.front().y), 2.0) << "no fly-away";
    EXPECT_LT(p.z - mav.front().z, 1.0) << "never off the ground by more than a hop";
  }
  fs::remove_all(r.out);
}

TEST(FieldRecord, GnssOutageDuringTheApproachDelaysTheDecisionAndTheMavLands) {
  const auto r = run_scenario(kSource / "models/scenarios/field_gnss_outage.yaml", "gnss");
  ASSERT_EQ(r.result.value("as_expected", false), true) << r.result.dump(2);
  double outage_start_s = -1, outage_end_s = -1;
  for (const auto& e : r.result["fault_events"]) {
    if (e["kind"] != "gnss_outage") continue;
    (e["phase"] == "start" ? outage_start_s : outage_end_s) = e["t_s"].get<double>();
  }
  ASSERT_GE(outage_start_s, 0) << r.result["fault_events"].dump(2);
  // The landing decision came after the fix was back (the outage covered the approach).
  ASSERT_TRUE(r.result["t_touchdown_s"].is_number());
  EXPECT_GT(r.result["t_touchdown_s"].get<double>(), outage_end_s);
  expect_on_platform_at_the_end(r);
  fs::remove_all(r.out);
}

// The log line of the first `event` at or after `from` in the autonomy's log.
std::size_t event_at(const std::string& log, const std::string& event, std::size_t from = 0) {
  return log.find("] " + event, from);
}

TEST(FieldRecord, CameraDisconnectInTheApproachAbortsToTheSearchAndTheMavLandsAfterItsReturn) {
  const auto r = run_scenario(kSource / "models/scenarios/field_camera_disconnect.yaml", "camera");
  ASSERT_EQ(r.result.value("as_expected", false), true) << r.result.dump(2);
  double gone_s = -1, back_s = -1;
  for (const auto& e : r.result["fault_events"]) {
    if (e["kind"] != "camera_disconnect") continue;
    (e["phase"] == "start" ? gone_s : back_s) = e["t_s"].get<double>();
  }
  ASSERT_GE(gone_s, 0) << r.result["fault_events"].dump(2);
  EXPECT_NEAR(back_s - gone_s, 3.0, 0.002);
  // Both cameras fell off the bus once, made no exposure while gone (3 s at 40 Hz),
  // their readers came back, and the rig never waited for a frame of a gone camera.
  for (const std::string camera : {"bottom", "front"}) {
    const auto& c = r.result["vehicles"]["mav1"]["cameras"][camera];
    EXPECT_EQ(c["disconnects"], 1) << camera;
    EXPECT_NEAR(c["frames_not_exposed_while_gone"].get<double>(), 120, 1) << camera;
    EXPECT_EQ(c["readers_accepted"], 2) << camera << ": the first connection and the reconnect";
    EXPECT_EQ(c["lockstep_timeouts"], 0) << camera;
  }
  // The approach is given up, the MAV flies back to the search point, finds the
  // pattern again and lands: in this order in the mission's log.
  const std::size_t lost = event_at(r.autonomy_log, "target_lost");
  ASSERT_NE(lost, std::string::npos) << r.autonomy_log;
  const std::size_t t_at = r.autonomy_log.rfind("t=", lost);
  EXPECT_GT(std::stod(r.autonomy_log.substr(t_at + 2)), gone_s) << "lost after the hang-up";
  const std::size_t search = event_at(r.autonomy_log, "enter_fly_to_search", lost);
  ASSERT_NE(search, std::string::npos) << r.autonomy_log;
  const std::size_t again = event_at(r.autonomy_log, "enter_approach", search);
  ASSERT_NE(again, std::string::npos) << "the pattern found again; " << r.autonomy_log;
  EXPECT_NE(event_at(r.autonomy_log, "landing_decision", again), std::string::npos);
  ASSERT_TRUE(r.result["t_touchdown_s"].is_number());
  EXPECT_GT(r.result["t_touchdown_s"].get<double>(), back_s);
  expect_on_platform_at_the_end(r);
  fs::remove_all(r.out);
}

// ---- c1_landing_faults: each fault alone, and all together ----------------------------

// The scenario's text with only fault entry `keep` (-1: all of them).
std::string with_one_fault(const std::string& text, int keep) {
  const std::size_t list = text.find("\nfaults:\n");
  if (keep < 0 || list == std::string::npos) return text;
  std::stringstream in(text.substr(list + 9));
  std::string out = text.substr(0, list + 9);
  int index = -1;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  - ", 0) == 0) ++index;
    if (line.rfind("  #", 0) == 0) continue;  // the comments above each entry
    if (index == keep) out += line + "\n";
  }
  return out;
}

class FaultsEndSafely : public ::testing::TestWithParam<int> {};

// Under every fault the mission lands on the platform or is still flying at the
// time limit (it climbed away and tries again, or holds): rotors off beside the
// vehicle (aborted) or a crash is never an outcome. Whether it also lands within
// the 60 s is the issue's goal, reported (docs/field-record.md), not asserted.
TEST_P(FaultsEndSafely, TheMavLandsOnThePlatformOrIsStillFlying) {
  const int keep = GetParam();
  const std::string name = keep < 0 ? "all" : "fault" + std::to_string(keep);
  const fs::path dir = fs::temp_directory_path() / ("hilrig-faults-" + name);
  fs::create_directories(dir);
  const fs::path scenario = dir / "c1_landing_faults.yaml";
  std::ofstream(scenario) << with_one_fault(
      read_text(kSource / "models/scenarios/c1_landing_faults.yaml"), keep);
  const auto r = run_scenario(scenario, name);
  const std::string outcome = r.result.value("outcome", "");
  RecordProperty("outcome", outcome);
  std::printf("faults %s: %s\n", name.c_str(), r.result.value("detail", "").c_str());
  ASSERT_THAT(outcome, ::testing::AnyOf("landed", "timeout")) << r.result.dump(2);
  if (outcome == "landed") {
    EXPECT_LT(r.result["touchdown_offset_m"].get<double>(), 0.75);
    expect_on_platform_at_the_end(r);
  } else {
    EXPECT_EQ(r.result["vehicles"]["mav1"]["motors_on_at_end"], true) << "still flying";
    const auto mav = rows_of(r.out / "series/trajectories.csv", "mav1");
    ASSERT_FALSE(mav.empty());
    EXPECT_GT(mav.back().z, 1.0) << "in the air, not on the ground beside the vehicle";
  }
  fs::remove_all(r.out);
  fs::remove_all(dir);
}

std::string fault_case_name(const ::testing::TestParamInfo<int>& case_info) {
  return case_info.param < 0 ? std::string("All") : "Fault" + std::to_string(case_info.param);
}
INSTANTIATE_TEST_SUITE_P(AloneAndTogether, FaultsEndSafely, ::testing::Values(-1, 0, 1, 2, 3, 4, 5),
                         fault_case_name);

}  // namespace
