// The counts: 10^5 seeded random instances and time-optimality on
// 10^3 instances. Override with HILRIG_PLANNER_CASES, HILRIG_PLANNER_OPT_CASES
// and HILRIG_PLANNER_SEED.
#include <gtest/gtest.h>

#include "planner_properties.hpp"

namespace autonomy::planning {
namespace {

using testing::env_or;

TEST(AxisSolverRandom, FullCount) {
  testing::run_random(env_or("HILRIG_PLANNER_CASES", 100000), env_or("HILRIG_PLANNER_SEED", 1),
                      true);
}

TEST(SynchronizedRandom, FullCount) {
  testing::run_synchronized_random(env_or("HILRIG_PLANNER_SYNC_CASES", 20000),
                                   env_or("HILRIG_PLANNER_SEED", 1));
}

TEST(TimeOptimality, FullCount) {
  testing::check_optimality(env_or("HILRIG_PLANNER_OPT_CASES", 1000),
                            env_or("HILRIG_PLANNER_SEED", 1));
}

}  // namespace
}  // namespace autonomy::planning
