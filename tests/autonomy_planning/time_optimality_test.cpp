// Time-optimality against the discretised minimum-time search of
// planner_properties.hpp, on a few instances (the slow suite runs 1000).
#include <gtest/gtest.h>

#include "planner_properties.hpp"

namespace autonomy::planning {
namespace {

using testing::env_or;

TEST(TimeOptimality, UnitCount) {
  testing::check_optimality(env_or("HILRIG_PLANNER_OPT_UNIT_CASES", 8),
                            env_or("HILRIG_PLANNER_SEED", 1));
}

TEST(SynchronizedRandom, UnitCount) {
  testing::run_synchronized_random(env_or("HILRIG_PLANNER_SYNC_UNIT_CASES", 1000),
                                   env_or("HILRIG_PLANNER_SEED", 1));
}

}  // namespace
}  // namespace autonomy::planning
