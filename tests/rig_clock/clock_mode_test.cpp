// Clock mode text: the three accepted forms, and errors that name the input.
#include "rig/clock/clock_mode.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace rig::clock {
namespace {

TEST(ClockMode, ParsesTheThreeForms) {
  EXPECT_EQ(ClockMode::parse("lockstep").kind, ClockKind::kLockstep);
  EXPECT_FALSE(ClockMode::parse("lockstep").paced());
  EXPECT_EQ(ClockMode::parse("realtime").kind, ClockKind::kRealtime);
  EXPECT_DOUBLE_EQ(ClockMode::parse("realtime").scale, 1.0);
  const ClockMode s = ClockMode::parse("scaled:2.5");
  EXPECT_EQ(s.kind, ClockKind::kScaled);
  EXPECT_DOUBLE_EQ(s.scale, 2.5);
  EXPECT_EQ(ClockMode::parse(s.to_string()).scale, 2.5);
}

TEST(ClockMode, RejectsBadTextNamingIt) {
  for (const char* bad :
       {"", "Lockstep", "scaled:", "scaled:0", "scaled:-1", "scaled:2x", "scaled:nan"}) {
    try {
      ClockMode::parse(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + bad + "'"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace rig::clock
