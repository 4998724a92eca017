// Visual height correction: offset from the pattern's known height, and the
// paper's failure (a spurious detection about 10 cm above the pattern).
#include "autonomy/estimation/visual_height.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using namespace autonomy::estimation;

constexpr double kPatternHeight = 1.7;

VisualHeightParams params() {
  VisualHeightParams p;  // the values of models/autonomy/estimation.yaml
  p.window = 9;
  p.min_samples = 3;
  p.time_constant_s = 1.0;
  p.max_rate_m_s = 0.5;
  p.gate_m = 0.3;
  p.min_height_above_pattern_m = 1.0;
  p.min_confidence = 0.85;
  return p;
}

// A measurement of a MAV truly at `true_height` above ground whose barometer
// reads `baro`, with ring noise.
VisualHeightMeasurement measure(double t, double true_height, double baro, double noise) {
  return {t, true_height - kPatternHeight + noise, baro, true, 0.95};
}

TEST(VisualHeight, LearnsTheBarometerOffsetAndIgnoresTheSpuriousDetection) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n(0.0, 0.03);
  VisualHeightCorrection h(params(), kPatternHeight);
  const double drift = 0.8;  // barometer reads 0.8 m low
  double t = 0;
  double height = 8.0;
  for (; t < 6.0; t += 0.025, height -= 0.025 * 0.8) {
    h.update(measure(t, height, height - drift, n(rng)));
  }
  ASSERT_TRUE(h.valid());
  EXPECT_NEAR(h.offset_m(), drift, 0.03);
  EXPECT_NEAR(h.corrected_height_m(height - drift), height, 0.03);
  // The spurious detection: "10 cm above the pattern" while the MAV is 1.5 m above it.
  const double before = h.offset_m();
  VisualHeightMeasurement spurious =
      measure(t, kPatternHeight + 1.5, kPatternHeight + 1.5 - drift, 0);
  spurious.body_height_above_pattern_m = 0.1;
  EXPECT_EQ(h.update(spurious), HeightUpdate::kRejectedTooClose);
  // The same kind of error well above the pattern: gated against the median.
  spurious.body_height_above_pattern_m = 1.5 + 1.2;
  EXPECT_EQ(h.update(spurious), HeightUpdate::kRejectedOutlier);
  EXPECT_EQ(h.outliers(), 1);
  EXPECT_DOUBLE_EQ(h.offset_m(), before);
  // Measurements without the ring or with low confidence do not count.
  VisualHeightMeasurement m = measure(t, 3.0, 3.0 - drift, 0);
  m.ring_measured = false;
  EXPECT_EQ(h.update(m), HeightUpdate::kRejectedNoRing);
  m.ring_measured = true;
  m.confidence = 0.5;
  EXPECT_EQ(h.update(m), HeightUpdate::kRejectedConfidence);
  m.baro_height_m = NAN;
  EXPECT_EQ(h.update(m), HeightUpdate::kRejectedInvalid);
  EXPECT_DOUBLE_EQ(h.offset_m(), before);
}

TEST(VisualHeight, FollowsARealBarometerDriftAtTheRateLimit) {
  VisualHeightCorrection h(params(), kPatternHeight);
  double t = 0;
  for (; t < 2.0; t += 0.025) h.update(measure(t, 6.0, 6.0, 0));
  EXPECT_NEAR(h.offset_m(), 0.0, 1e-9);
  // The barometer jumps by 0.6 m (all later measurements agree on it).
  const double t_jump = t;
  for (int i = 0; i < 4; ++i, t += 0.025) {
    EXPECT_EQ(h.update(measure(t, 6.0, 5.4, 0)), HeightUpdate::kRejectedOutlier);
  }
  EXPECT_EQ(h.offset_m(), 0.0) << "four of nine samples do not move the median";
  for (; t < t_jump + 6.0; t += 0.025) {
    h.update(measure(t, 6.0, 5.4, 0));
    // Bound from the last accepted sample before the jump.
    EXPECT_LE(h.offset_m(), 0.5 * (t - (t_jump - 0.025)) + 1e-9) << "rate limit";
  }
  EXPECT_NEAR(h.offset_m(), 0.6, 0.01);
}

TEST(VisualHeight, WaitsForEnoughSamplesBeforeTheFirstOffset) {
  VisualHeightCorrection h(params(), kPatternHeight);
  EXPECT_EQ(h.update(measure(0.0, 5, 4, 0)), HeightUpdate::kWaiting);
  EXPECT_EQ(h.update(measure(0.1, 5, 4, 0)), HeightUpdate::kWaiting);
  EXPECT_FALSE(h.valid());
  EXPECT_EQ(h.update(measure(0.2, 5, 4, 0)), HeightUpdate::kAccepted);
  EXPECT_NEAR(h.offset_m(), 1.0, 1e-12);
}

}  // namespace
