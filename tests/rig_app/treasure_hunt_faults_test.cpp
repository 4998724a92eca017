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

// The releases the mission reported ("[autonomy mav1 t=68.12] released ...") at least
// `before_end_s` before `end_s`: a disk let go in the last second is still falling when
// the trial ends, and the judge counts it nowhere.
long releases_before(const std::string& log, double end_s, double before_end_s) {
  long n = 0;
  const std::string needle = "] released";
  for (auto at = log.find(needle); at != std::string::npos; at = log.find(needle, at + 1)) {
    const auto t_at = log.rfind("t=", at);
    if (t_at != std::string::npos && std::stod(log.substr(t_at + 2)) < end_s - before_end_s) ++n;
  }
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
  // (A disk let go later may land in time or not; one the node's timeout dropped over
  // the zone counts without a release: so at least, not exactly.)
  EXPECT_GE(hunt["delivered"].get<long>(),
            releases_before(r.autonomy_log, r.result["sim_time_s"].get<double>(), 3.0))
      << "each release lands a disk in the zone" << hunt.dump(2) << r.autonomy_log;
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
  if (!HasFailure()) fs::remove_all(r.out);  // kept for a look when it failed
}

TEST(TreasureHuntFaults, RodSwitchStuckOpenTheDescentStopsOnTheSafetyHeight) {
  const auto r = run_scenario(kSource / "models/scenarios/c3_fault_rod_switch_stuck.yaml", "rod");
  expect_survived(r);
  EXPECT_THAT(r.autonomy_log, HasSubstr("] safety_height"));
  EXPECT_THAT(r.autonomy_log, Not(HasSubstr("] contact")));
  EXPECT_THAT(r.autonomy_log, HasSubstr("] picked"));  // judged by the attached check alone
  if (!HasFailure()) fs::remove_all(r.out);            // kept for a look when it failed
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
  if (!HasFailure()) fs::remove_all(r.out);  // kept for a look when it failed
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
  if (!HasFailure()) fs::remove_all(r.out);  // kept for a look when it failed
}

}  // namespace
