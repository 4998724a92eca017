// The base station's averaging: a known offset comes back exactly, the mean
// covers only the window, white noise shrinks by sqrt(n), an outage empties the
// window (no_fix, then surveying until min_fixes), and fixes without time or
// out of order are skipped and counted.
#include "basestation/app/correction_averager.hpp"

#include <gtest/gtest.h>

#include <random>

namespace basestation::app {
namespace {

namespace gnss = firmware_bridge::gnss;
using firmware_bridge::telemetry::CorrectionStatus;

const gnss::Geodetic kSurveyed{24.4534, 54.3768, 6.5};
constexpr std::int64_t kT0 = 1'489'838'400'000'000'000LL;
constexpr std::int64_t kEpochNs = 200'000'000;

gnss::GnssFix fix_at(const Eigen::Vector3d& offset_ned_m, int k) {
  const gnss::Geodetic g = gnss::LocalTangentFrame(kSurveyed).to_geodetic(
      {offset_ned_m.x(), offset_ned_m.y(), offset_ned_m.z()});
  gnss::GnssFix f;
  f.fix_type = gnss::FixType::kFix3D;
  f.latitude_deg = g.latitude_deg;
  f.longitude_deg = g.longitude_deg;
  f.geoid_separation_m = -33.0;
  f.altitude_msl_m = g.height_m - f.geoid_separation_m;
  f.utc_time_ns = kT0 + k * kEpochNs;
  f.time_valid = true;
  return f;
}

TEST(CorrectionAverager, SurveysThenReportsAKnownOffset) {
  CorrectionAverager a(kSurveyed, 2.0, 5);
  const Eigen::Vector3d offset(3.25, -1.5, 2.0);
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(a.add(fix_at(offset, k)));
    EXPECT_EQ(a.status(), CorrectionStatus::surveying);
    EXPECT_FALSE(a.offset_ned_m());
  }
  a.add(fix_at(offset, 4));
  EXPECT_EQ(a.status(), CorrectionStatus::correcting);
  ASSERT_TRUE(a.offset_ned_m());
  EXPECT_LT((*a.offset_ned_m() - offset).norm(), 1e-6);  // exact through ECEF
  EXPECT_EQ(*a.newest_utc_ns(), kT0 + 4 * kEpochNs);
}

TEST(CorrectionAverager, MeansOnlyTheLastWindow) {
  CorrectionAverager a(kSurveyed, 2.0, 5);
  for (int k = 0; k < 30; ++k) a.add(fix_at(Eigen::Vector3d(k < 20 ? 0.0 : 10.0, 0, 0), k));
  // 2 s at 5 Hz: the ten newest fixes (k = 20..29), all at 10 m.
  EXPECT_EQ(a.fixes(), 10u);
  EXPECT_NEAR(a.offset_ned_m()->x(), 10.0, 1e-6);
  a.add(fix_at(Eigen::Vector3d(0, 0, 0), 30));
  EXPECT_EQ(a.fixes(), 10u);
  EXPECT_NEAR(a.offset_ned_m()->x(), 9.0, 1e-6);
}

TEST(CorrectionAverager, WhiteNoiseShrinksWithTheWindow) {
  // sigma 0.3 m per fix, 10 fixes per window: sigma of the mean 0.095 m. Over
  // 400 independent windows the sample standard deviation lies within 4
  // standard errors (0.095 * 4 / sqrt(2 * 400) = 0.013 m).
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);
  const Eigen::Vector3d offset(1.0, 2.0, 3.0);
  double sum2 = 0;
  const int windows = 400;
  int k = 0;
  for (int w = 0; w < windows; ++w) {
    CorrectionAverager a(kSurveyed, 2.0, 10);
    for (int i = 0; i < 10; ++i, ++k)
      a.add(fix_at(offset + Eigen::Vector3d(noise(rng), noise(rng), 0), k));
    ASSERT_EQ(a.status(), CorrectionStatus::correcting);
    sum2 += std::pow(a.offset_ned_m()->x() - offset.x(), 2);
  }
  EXPECT_NEAR(std::sqrt(sum2 / windows), 0.3 / std::sqrt(10.0), 0.013);
}

TEST(CorrectionAverager, AnOutageEmptiesTheWindow) {
  CorrectionAverager a(kSurveyed, 2.0, 5);
  for (int k = 0; k < 10; ++k) a.add(fix_at(Eigen::Vector3d(1, 1, 1), k));
  ASSERT_EQ(a.status(), CorrectionStatus::correcting);
  gnss::GnssFix outage;
  outage.utc_time_ns = kT0 + 10 * kEpochNs;
  outage.time_valid = true;  // epochs keep coming, without a position
  ASSERT_TRUE(a.add(outage));
  EXPECT_EQ(a.status(), CorrectionStatus::no_fix);
  EXPECT_FALSE(a.offset_ned_m());
  EXPECT_EQ(a.fixes(), 0u);
  a.add(fix_at(Eigen::Vector3d(1, 1, 1), 11));
  EXPECT_EQ(a.status(), CorrectionStatus::surveying);
  for (int k = 12; k < 16; ++k) a.add(fix_at(Eigen::Vector3d(1, 1, 1), k));
  EXPECT_EQ(a.status(), CorrectionStatus::correcting);
  EXPECT_EQ(a.counters().no_fix, 1u);
}

TEST(CorrectionAverager, SkipsFixesWithoutTimeOrOutOfOrder) {
  CorrectionAverager a(kSurveyed, 2.0, 1);
  auto f = fix_at(Eigen::Vector3d(1, 0, 0), 5);
  EXPECT_TRUE(a.add(f));
  EXPECT_FALSE(a.add(f));  // the same epoch again (NMEA and UBX of one epoch)
  EXPECT_FALSE(a.add(fix_at(Eigen::Vector3d(5, 0, 0), 4)));
  auto no_time = fix_at(Eigen::Vector3d(5, 0, 0), 6);
  no_time.time_valid = false;
  EXPECT_FALSE(a.add(no_time));
  EXPECT_EQ(a.counters().skipped_old, 2u);
  EXPECT_EQ(a.counters().skipped_no_time, 1u);
  EXPECT_NEAR(a.offset_ned_m()->x(), 1.0, 1e-6);
}

}  // namespace
}  // namespace basestation::app
