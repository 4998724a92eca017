// The flight-time safety net: counted from the first step in the air, fires
// once just past the limit, and stays landing.
#include "autonomy/app/flight_time_limit.hpp"

#include <gtest/gtest.h>

namespace autonomy::app {
namespace {

using missions::FcStatus;

TEST(FlightTimeLimit, CountsFromTheFirstStepInTheAir) {
  FlightTimeLimit limit(10.0);
  EXPECT_FALSE(limit.exceeded(100.0));  // on the ground: no flight yet
  limit.observe(100.0, FcStatus::standby);
  limit.observe(101.0, FcStatus::taking_off);
  EXPECT_FALSE(limit.exceeded(200.0));
  limit.observe(102.0, FcStatus::in_air);  // the flight starts here
  limit.observe(105.0, FcStatus::in_air);  // and not again
  EXPECT_FALSE(limit.exceeded(112.0));     // exactly the limit: still flying
  EXPECT_FALSE(limit.landing());
  EXPECT_TRUE(limit.exceeded(112.02));
  EXPECT_TRUE(limit.landing());
  EXPECT_FALSE(limit.exceeded(112.04));  // once
  EXPECT_TRUE(limit.landing());
}

TEST(FlightTimeLimit, ALandingInBetweenDoesNotRestartTheFlight) {
  FlightTimeLimit limit(10.0);
  limit.observe(0.0, FcStatus::in_air);
  limit.observe(5.0, FcStatus::standby);
  limit.observe(6.0, FcStatus::in_air);
  EXPECT_TRUE(limit.exceeded(10.5));  // the battery counts the first take-off
}

}  // namespace
}  // namespace autonomy::app
