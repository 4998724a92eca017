// The laser height correction against the rig's own LIDAR-Lite and barometer
// models (the truth is the flown height profile): it follows the truth where the
// laser is good, and the paper's sunlight fault (low but valid ranges above 6 m)
// neither moves the offset nor relocks it. The paper's rule alone (any range in
// 0.1-6 m corrects the offset) is run beside it to show that the fault bites.
#include "autonomy/estimation/laser_height.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/sensors/barometer.hpp"
#include "rig/sensors/lidar_lite.hpp"

namespace {

using autonomy::estimation::LaserHeightCorrection;
using autonomy::estimation::LaserHeightParams;
using autonomy::estimation::LaserRange;
using autonomy::estimation::LaserUpdate;
using firmware_bridge::params::ParameterNode;

const std::string kModels = std::string(HILRIG_TEST_SOURCE_DIR) + "/models";

LaserHeightParams params() {
  return LaserHeightParams::load(
      ParameterNode::load_file(kModels + "/autonomy/estimation.yaml").child("laser_height"));
}

// Height of the body origin above the flat ground over a flight: on the ground,
// climb to 4 m, explore, climb to 8 m (sunlight above 6 m), descend to a disk.
double truth_height_m(double t_s) {
  if (t_s < 3) return 0.07;
  if (t_s < 7) return 0.07 + (t_s - 3);        // 1 m/s up to 4.07 m
  if (t_s < 30) return 4.07;                   // exploration height
  if (t_s < 34) return 4.07 + (t_s - 30);      // up to 8.07 m
  if (t_s < 154) return 8.07;                  // two minutes in the sun
  if (t_s < 161.5) return 8.07 - (t_s - 154);  // down to 0.57 m
  return 0.57;
}
double climb_m_s(double t_s) {
  if (t_s >= 3 && t_s < 7) return 1.0;
  if (t_s >= 30 && t_s < 34) return 1.0;
  if (t_s >= 154 && t_s < 161.5) return -1.0;
  return 0.0;
}

// Well beyond the 6 m gate: the LIDAR's far error (10 cm, 1 sigma) no longer brings
// true ground returns into it; only sunlight returns can be there.
constexpr double kBeyondRangeM = 6.5;

// Back in range after minutes on the barometer, the offset takes up its drift with
// the filter's time constant (0.5 s): judged from this long after.
constexpr double kReconvergeS = 3.0;

struct Flight {
  double worst_error_below_6m = 0, worst_naive_error = 0;
  //! Above 6 m: the error beyond the barometer's own drift since it climbed past 6 m,
  //! and how far the offset moved.
  double worst_error_above_6m = 0, offset_moved_above_6m = 0;
  int false_returns_in_gate = 0;
  int relocks = 0;
  int relocks_above_6m = 0;
};

Flight fly(bool sunlight, std::uint64_t seed) {
  const auto lidar_p = rig::sensors::LidarLiteParams::load(
      ParameterNode::load_file(kModels + "/sensors/lidar_lite_v3.yaml"));
  const auto baro_p = rig::sensors::BarometerParams::load(
      ParameterNode::load_file(kModels + "/sensors/barometer.yaml"));
  rig::sensors::LidarLiteModel lidar(lidar_p, seed);
  rig::sensors::BarometerModel baro(baro_p, seed + 1);
  lidar.set_sunlight(sunlight);
  const LaserHeightParams p = params();
  LaserHeightCorrection estimator(p);
  double naive_offset = 0;  // the paper's rule: every range in the gate corrects
  const double dt = 0.02;   // 50 Hz, the LIDAR's rate
  const double field_altitude_m = 20.0;
  double baro_zero = 0, baro_filtered = 0;
  double offset_at_6m = 0, drift_at_6m = 0;
  bool above = false;
  double left_above_s = -1e9;
  Flight f;
  for (int i = 0; i * dt < 175; ++i) {
    const double t = i * dt;
    const double h = truth_height_m(t);
    const double lidar_height = h - p.mount_depth_m;
    const auto b = baro.step(dt, field_altitude_m + h, h, t > 2);
    if (i == 0) baro_zero = b.altitude_m - h;  // the N1 zeroes its height at start
    // The N1's height is its barometer smoothed with the IMU: a 0.2 s low-pass here.
    baro_filtered += (i == 0 ? 1.0 : 1 - std::exp(-dt / 0.2)) * (b.altitude_m - baro_filtered);
    const double baro_h = baro_filtered - baro_zero;
    const auto s = lidar.measure(dt, lidar_height, lidar_height);
    LaserRange m;
    m.stamp_s = t;
    m.range_m = s.distance_cm / 100.0;
    m.valid_return = s.status == rig::sensors::LidarReturn::kOk;
    m.baro_height_m = baro_h;
    m.commanded_climb_m_s = climb_m_s(t);
    const LaserUpdate u = estimator.update(m);
    if (u == LaserUpdate::kRelocked) {
      ++f.relocks;
      if (h > kBeyondRangeM) ++f.relocks_above_6m;
    }
    const double vertical = m.range_m;
    if (m.valid_return && vertical >= p.min_range_m && vertical <= p.max_range_m) {
      naive_offset += (1 - std::exp(-dt / p.time_constant_s)) *
                      (vertical + p.mount_depth_m - baro_h - naive_offset);
      if (s.sunlight_false_return) ++f.false_returns_in_gate;
    }
    if (t < 10) continue;  // the offset locks on the ground and during the climb
    const double error = estimator.corrected_height_m(baro_h) - h;
    if (h > kBeyondRangeM && !above) offset_at_6m = estimator.offset_m(), drift_at_6m = b.drift_m;
    if (above && h <= kBeyondRangeM) left_above_s = t;
    above = h > kBeyondRangeM;
    if (above) {
      f.offset_moved_above_6m =
          std::max(f.offset_moved_above_6m, std::fabs(estimator.offset_m() - offset_at_6m));
      f.worst_error_above_6m =
          std::max(f.worst_error_above_6m, std::fabs(error - (b.drift_m - drift_at_6m)));
    } else if (t - left_above_s > kReconvergeS) {
      f.worst_error_below_6m = std::max(f.worst_error_below_6m, std::fabs(error));
    }
    f.worst_naive_error = std::max(f.worst_naive_error, std::fabs(baro_h + naive_offset - h));
  }
  return f;
}

TEST(LaserHeight, FollowsTheGroundWhereTheLaserIsGood) {
  const Flight f = fly(false, 11);
  EXPECT_GE(f.relocks, 1);  // the first offset, on the ground
  // Below 6 m: the LIDAR's own error (up to about 10 cm here) and the barometer's noise.
  EXPECT_LT(f.worst_error_below_6m, 0.3);
  // Above the gate the offset is kept: the height is the barometer's, drift and all
  // (judged against the drift since; what remains is the offset's error when it left
  // the gate: the LIDAR's far accuracy of 10 cm and 1 % + 1 % systematic error).
  EXPECT_LT(f.offset_moved_above_6m, 1e-9);
  EXPECT_LT(f.worst_error_above_6m, 0.5);
}

TEST(LaserHeight, SunlightAboveSixMetresMovesNothing) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Flight f = fly(true, seed);
    // The fault really produces low ranges inside the paper's 0.1-6 m gate ...
    ASSERT_GT(f.false_returns_in_gate, 100) << "seed " << seed;
    // ... which drag the paper's estimate metres off ...
    EXPECT_GT(f.worst_naive_error, 1.0) << "seed " << seed;
    // ... and never ours: two minutes at 8 m on the barometer alone, the offset
    // untouched and no relock up there.
    EXPECT_EQ(f.relocks_above_6m, 0) << "seed " << seed;
    EXPECT_LT(f.offset_moved_above_6m, 1e-9) << "seed " << seed;
    EXPECT_LT(f.worst_error_above_6m, 0.5) << "seed " << seed;
    EXPECT_LT(f.worst_error_below_6m, 0.3) << "seed " << seed;
  }
}

// An estimator locked by 0.4 s of level ranges at `height_m` over flat ground, the
// barometer reading the same; `m` is left at the last of those ranges.
LaserHeightCorrection locked_at(const LaserHeightParams& p, double height_m, LaserRange& m) {
  LaserHeightCorrection est(p);
  m.baro_height_m = height_m;
  for (int i = 0; i < 20; ++i) {
    m.stamp_s = i * 0.02;
    m.range_m = height_m - p.mount_depth_m;
    est.update(m);
  }
  return est;
}

TEST(LaserHeight, ANewGroundLevelRelocksOnlyFromAgreeingRanges) {
  const LaserHeightParams p = params();
  LaserRange m;
  LaserHeightCorrection est = locked_at(p, 2.0, m);
  ASSERT_TRUE(est.valid());
  EXPECT_NEAR(est.corrected_height_m(2.0), 2.0, 0.01);
  // Over a 0.8 m platform the laser says 1.2 m: first refused, then agreeing ranges
  // at a constant barometric height relock the offset to the new surface.
  int refused = 0;
  LaserUpdate last = LaserUpdate::kInvalid;
  for (int i = 20; i < 40 && last != LaserUpdate::kRelocked; ++i) {
    m.stamp_s = i * 0.02;
    m.range_m = 1.2 - p.mount_depth_m;
    last = est.update(m);
    if (last == LaserUpdate::kInconsistent) ++refused;
  }
  EXPECT_EQ(last, LaserUpdate::kRelocked);
  EXPECT_EQ(refused, p.relock_samples - 1);
  EXPECT_NEAR(est.corrected_height_m(2.0), 1.2, 0.01);
  // At 3 m a steady short range metres off the offset (a payload swinging into the
  // beam) is refused however long it stays.
  LaserRange at3;
  LaserHeightCorrection high = locked_at(p, 3.0, at3);
  ASSERT_TRUE(high.valid());
  ASSERT_NEAR(high.corrected_height_m(3.0), 3.0, 0.01);
  for (int i = 20; i < 100; ++i) {
    at3.stamp_s = i * 0.02;
    at3.range_m = 0.3;
    EXPECT_NE(high.update(at3), LaserUpdate::kRelocked) << i;
  }
  EXPECT_NEAR(high.corrected_height_m(3.0), 3.0, 0.01);
  // And while a disk hangs, ranges within its reach are not the ground at all.
  est.set_payload_hanging(true);
  m.range_m = p.payload_reach_m - 0.1;
  EXPECT_EQ(est.update(m), LaserUpdate::kOutOfRange);
  est.set_payload_hanging(false);
  // Ranges that jump about (as sunlight returns do) never relock.
  for (int i = 40; i < 400; ++i) {
    m.stamp_s = i * 0.02;
    m.range_m = 0.3 + 2.7 * ((i * 37) % 100) / 100.0;
    if (std::fabs(m.range_m + p.mount_depth_m - 1.2) < p.gate_m) continue;
    EXPECT_NE(est.update(m), LaserUpdate::kRelocked) << i;
  }
  // A tilted body: the range along the axis is longer than the height.
  LaserHeightCorrection tilted(p);
  const double tilt = 0.3;
  m.q_body_to_ned_wxyz = {std::cos(tilt / 2), std::sin(tilt / 2), 0, 0};
  for (int i = 0; i < 20; ++i) {
    m.stamp_s = i * 0.02;
    m.range_m = 3.0 / std::cos(tilt);
    tilted.update(m);
  }
  EXPECT_NEAR(tilted.last_laser_height_m(), 3.0 + p.mount_depth_m * std::cos(tilt), 1e-9);
}

}  // namespace
