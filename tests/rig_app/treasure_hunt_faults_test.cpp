// The treasure hunt's faults that must be survived (issue 18), each a scenario file
// (models/scenarios/c3_fault_*.yaml, seed 1): real rig, autonomy and base-station
// processes in lockstep. The judge's physics (result.json) and the truth
// (series/trajectories.csv) are checked beside the mission's own account (its log).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "scenario_run.hpp"

namespace {

using namespace hilrig_test;
using ::testing::HasSubstr;
using ::testing::Not;

long count_of(const std::string& text, const std::string& needle) {
  long n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// What every fault run must show: nothing hit, the ceiling never reached, no disk let go
// by the mission outside the zone, and every release the mission reports a disk that
// came to rest in the zone or the box.
void expect_survived(const Run& r) {
  ASSERT_TRUE(r.result.is_object()) << "no result.json";
  EXPECT_EQ(r.result["outcome"], "time_limit") << r.result.dump(2) << r.autonomy_log;
  const auto& hunt = r.result["treasure_hunt"];
  EXPECT_EQ(hunt["collisions"], 0);
  EXPECT_EQ(hunt["ceiling_violations"], 0);
  EXPECT_EQ(r.result["missed_deadlines"], 0);
  EXPECT_EQ(count_of(r.autonomy_log, "] released"), hunt["delivered"].get<long>())
      << "each release lands a disk in the zone" << hunt.dump(2);
  EXPECT_GE(hunt["delivered"].get<int>(), 1) << hunt.dump(2) << r.autonomy_log;
}

TEST(TreasureHuntFaults, LidarSunlightTheMavNeverClimbsAwayAndStillDelivers) {
  const auto r = run_scenario(kSource / "models/scenarios/c3_fault_lidar_sunlight.yaml", "sun");
  expect_survived(r);
  // The 8 m transfer height and 1 m; the paper's MAV climbed to the 20 m ceiling.
  EXPECT_LT(r.result["treasure_hunt"]["max_height_m"].get<double>(), 9.0);
  double max_z = 0;
  for (const Row& p : rows_of(r.out / "series/trajectories.csv", "mav1"))
    max_z = std::max(max_z, p.z);
  EXPECT_LT(max_z, 9.0);
  // The false returns reached the estimator and it refused them.
  // (the autonomy's summary at exit: "laser height on, offset ..., rejected N")
  const auto at = r.autonomy_log.rfind("rejected ");
  ASSERT_NE(at, std::string::npos) << r.autonomy_log;
  EXPECT_GT(std::stol(r.autonomy_log.substr(at + 9)), 10) << r.autonomy_log.substr(at, 80);
  fs::remove_all(r.out);
}

TEST(TreasureHuntFaults, RodSwitchStuckOpenTheDescentStopsOnTheSafetyHeight) {
  const auto r = run_scenario(kSource / "models/scenarios/c3_fault_rod_switch_stuck.yaml", "rod");
  expect_survived(r);
  EXPECT_THAT(r.autonomy_log, HasSubstr("] safety_height"));
  EXPECT_THAT(r.autonomy_log, Not(HasSubstr("] contact")));
  EXPECT_THAT(r.autonomy_log, HasSubstr("] picked"));  // judged by the attached check alone
  fs::remove_all(r.out);
}

TEST(TreasureHuntFaults, WeakMagnetTheFallenDiskIsNoticedAndPickedAgain) {
  const auto r = run_scenario(kSource / "models/scenarios/c3_fault_weak_magnet.yaml", "magnet");
  expect_survived(r);
  const auto& hunt = r.result["treasure_hunt"];
  EXPECT_GE(hunt["lost"].get<int>(), 1) << "the disk fell off the weak magnet" << hunt.dump(2);
  const auto lost_at = r.autonomy_log.find("] disk_lost");
  ASSERT_NE(lost_at, std::string::npos) << r.autonomy_log;
  EXPECT_NE(r.autonomy_log.find("] picked", lost_at), std::string::npos)
      << "a pick after the loss" << r.autonomy_log;
  fs::remove_all(r.out);
}

TEST(TreasureHuntFaults, CanBusOffDuringTheCarryNothingIsReleasedOverTheWrongPlace) {
  const auto r = run_scenario(kSource / "models/scenarios/c3_fault_can_bus_off.yaml", "bus");
  expect_survived(r);
  // The node's command timeout let the disk go; the mission said so and went on.
  EXPECT_GE(r.result["vehicles"]["mav1"]["payload"]["command_timeouts"].get<int>(), 1)
      << r.result["vehicles"]["mav1"].dump(2);
  const auto lost_at = r.autonomy_log.find("] disk_lost");
  ASSERT_NE(lost_at, std::string::npos) << r.autonomy_log;
  EXPECT_NE(r.autonomy_log.find("] picked", lost_at), std::string::npos) << r.autonomy_log;
  fs::remove_all(r.out);
}

}  // namespace
