// Time conversions against values computed independently (Python datetime).
#include "firmware_bridge/gnss/fix.hpp"

#include <gtest/gtest.h>

namespace firmware_bridge::gnss {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

TEST(UtcTime, FieldsOfAKnownInstant) {
  // 2017-03-18 12:00:00 UTC (the MBZIRC finals) is Unix time 1489838400.
  const UtcFields f = utc_fields_from_unix_ns(1489838400 * kS + 250'000'000);
  EXPECT_EQ(f.year, 2017);
  EXPECT_EQ(f.month, 3);
  EXPECT_EQ(f.day, 18);
  EXPECT_EQ(f.hour, 12);
  EXPECT_EQ(f.minute, 0);
  EXPECT_EQ(f.second, 0);
  EXPECT_EQ(f.nanosecond, 250'000'000);
  EXPECT_EQ(unix_ns_from_utc_fields(f), 1489838400 * kS + 250'000'000);
}

TEST(UtcTime, RoundTripsAcrossLeapDaysAndYearEnds) {
  for (std::int64_t s : {0LL, 951782400LL /*2000-02-29*/, 1483228799LL, 4102444800LL}) {
    EXPECT_EQ(unix_ns_from_utc_fields(utc_fields_from_unix_ns(s * kS + 7)), s * kS + 7) << s;
  }
  const UtcFields leap = utc_fields_from_unix_ns(951782400LL * kS);
  EXPECT_EQ(leap.month, 2);
  EXPECT_EQ(leap.day, 29);
}

TEST(GpsTime, TimeOfWeekOfAKnownInstant) {
  // Python: ((2017-03-18T12:00 - 1980-01-06) + 18 s) mod one week = 561618 s.
  EXPECT_EQ(gps_time_of_week_ms(1489838400 * kS, 18), 561'618'000u);
}

TEST(GnssFix, SpeedAndCourse) {
  GnssFix f;
  f.vel_north_m_s = -3.0;
  f.vel_east_m_s = -4.0;
  EXPECT_DOUBLE_EQ(f.ground_speed_m_s(), 5.0);
  EXPECT_NEAR(f.course_deg(), 180.0 + 53.130102354, 1e-6);
}

}  // namespace
}  // namespace firmware_bridge::gnss
