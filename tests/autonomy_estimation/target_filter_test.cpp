// The target filter on the challenge's motion: a vehicle at 4.17 m/s (15 km/h)
// on a circle of 20 m radius, seen by two cameras at 40 Hz with noise and
// spurious detections, read at 50 Hz.
#include "autonomy/estimation/target_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

using namespace autonomy::estimation;

constexpr double kRadius = 20.0;
constexpr double kSpeed = 15.0 / 3.6;

Eigen::Vector2d truth_p(double t) {
  const double w = kSpeed / kRadius;
  return {kRadius * std::cos(w * t), kRadius * std::sin(w * t)};
}
Eigen::Vector2d truth_v(double t) {
  const double w = kSpeed / kRadius;
  return {-kSpeed * std::sin(w * t), kSpeed * std::cos(w * t)};
}

TargetFilterParams params() {
  TargetFilterParams p;  // the values of models/autonomy/estimation.yaml
  p.accel_psd_m2_s3 = 0.5;
  p.sigma_base_m = 0.05;
  p.sigma_per_m = 0.01;
  p.initial_velocity_sigma_m_s = 6.0;
  p.gate_chi2 = 13.8;
  p.reinit_after_rejections = 8;
  p.timeout_s = 2.0;
  p.max_measurement_age_s = 0.3;
  p.constant_turn = false;
  p.turn_rate_time_constant_s = 1.0;
  p.turn_rate_baseline_s = 0.5;
  p.turn_rate_max_rad_s = 0.6;
  p.turn_min_speed_m_s = 1.0;
  return p;
}

// Blind prediction, as in the last second of a landing: detections at 40 Hz
// (0.1 m noise) for `seen_s`, then none; the error of the estimate `blind_s`
// after the last detection, against the truth.
double blind_error_m(bool constant_turn, double seen_s, double blind_s,
                     Eigen::Vector2d (*truth)(double), std::uint64_t seed) {
  TargetFilterParams p = params();
  p.constant_turn = constant_turn;
  TargetFilter f(p);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (double t = 0; t <= seen_s; t += 0.025) {
    f.update({t, 0, truth(t) + Eigen::Vector2d(noise(rng), noise(rng)), 0.1});
    f.step(t);
  }
  return (f.step(seen_s + blind_s).p_world_m - truth(seen_s + blind_s)).norm();
}

Eigen::Vector2d straight_p(double t) {
  return {-10.0 + kSpeed * t * 0.8, 3.0 + kSpeed * t * 0.6};
}

struct RunResult {
  double p_rms = 0, v_rms = 0, p_max = 0, v_max = 0;
  TargetFilterStats stats;
};

// 30 s: camera 0 at k/40 s, camera 1 offset by 12.5 ms and delivered 20 ms late
// (so it arrives out of order); `outlier_every` > 0 adds a spurious detection
// 2 to 4 m away that often. Errors are taken at the 50 Hz steps after 5 s.
RunResult run(std::uint64_t seed, int outlier_every) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> away(2.0, 4.0), angle(0, 2 * M_PI);
  TargetFilter f(params());
  struct Pending {
    double deliver_s;
    TargetObservation obs;
  };
  std::vector<Pending> pending;
  RunResult r;
  double sp = 0, sv = 0;
  int n = 0, count = 0;
  for (int step = 0; step <= 50 * 30; ++step) {
    const double t = step / 50.0;
    // Generate detections captured up to t.
    while (count / 2 / 40.0 + (count % 2) * 0.0125 <= t) {
      const int cam = count % 2;
      const double stamp = count / 2 / 40.0 + cam * 0.0125;
      TargetObservation o;
      o.stamp_s = stamp;
      o.camera_id = cam;
      o.sigma_m = 0.1;
      o.p_world_m = truth_p(stamp) + 0.1 * Eigen::Vector2d(noise(rng), noise(rng));
      if (outlier_every > 0 && count % outlier_every == outlier_every - 1) {
        const double a = angle(rng);
        o.p_world_m += away(rng) * Eigen::Vector2d(std::cos(a), std::sin(a));
      }
      pending.push_back({stamp + (cam == 1 ? 0.02 : 0.005), o});
      ++count;
    }
    // Deliver those whose processing finished, in delivery order.
    std::vector<Pending> keep;
    for (const auto& p : pending) {
      if (p.deliver_s <= t) {
        f.update(p.obs);
      } else {
        keep.push_back(p);
      }
    }
    pending.swap(keep);
    const TargetEstimate e = f.step(t);
    if (t < 5.0) continue;
    EXPECT_TRUE(e.valid);
    const double ep = (e.p_world_m - truth_p(t)).norm();
    const double ev = (e.v_world_m_s - truth_v(t)).norm();
    sp += ep * ep;
    sv += ev * ev;
    r.p_max = std::max(r.p_max, ep);
    r.v_max = std::max(r.v_max, ev);
    ++n;
  }
  r.p_rms = std::sqrt(sp / n);
  r.v_rms = std::sqrt(sv / n);
  r.stats = f.stats();
  return r;
}

TEST(TargetFilter, ConvergesOnAVehicleDrivingACircleAtFifteenKmH) {
  const char* seed_env = std::getenv("TARGET_FILTER_SEED");
  const std::uint64_t seed = seed_env ? std::strtoull(seed_env, nullptr, 10) : 3;
  const RunResult r = run(seed, 0);
  RecordProperty("p_rms_m", std::to_string(r.p_rms));
  RecordProperty("v_rms_m_s", std::to_string(r.v_rms));
  std::printf("p_rms %.3f p_max %.3f v_rms %.3f v_max %.3f\n", r.p_rms, r.p_max, r.v_rms, r.v_max);
  // Detections carry 0.1 m noise per axis; the vehicle accelerates at 0.87 m/s^2.
  EXPECT_LT(r.p_rms, 0.1) << "seed " << seed;
  EXPECT_LT(r.p_max, 0.3) << "seed " << seed;
  EXPECT_LT(r.v_rms, 0.35) << "seed " << seed;
  EXPECT_LT(r.v_max, 1.2) << "seed " << seed;
  EXPECT_EQ(r.stats.initialisations, 1);
  EXPECT_EQ(r.stats.stale, 0);
  // Both cameras' detections are used, out-of-order ones included.
  EXPECT_GT(r.stats.accepted, 2 * 40 * 29);
}

// The paper's constant-velocity prediction leaves the curve along its tangent:
// after 1 s blind on the 20 m circle at 15 km/h the vehicle is 0.5 a t^2 = 0.43 m
// off it, plus the velocity's lag. The turn-rate model follows the curve: at most
// half that error (10 seeds, median), and no worse on a straight.
TEST(TargetFilter, ConstantTurnPredictsThroughTheCurveAtHalfTheConstantVelocityError) {
  std::vector<double> cv, ct, cv_straight, ct_straight;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    cv.push_back(blind_error_m(false, 8.0, 1.0, truth_p, seed));
    ct.push_back(blind_error_m(true, 8.0, 1.0, truth_p, seed));
    cv_straight.push_back(blind_error_m(false, 8.0, 1.0, straight_p, seed));
    ct_straight.push_back(blind_error_m(true, 8.0, 1.0, straight_p, seed));
  }
  const auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[4] + v[5]);
  };
  std::printf("blind 1 s: curve cv %.3f ct %.3f m; straight cv %.3f ct %.3f m\n", median(cv),
              median(ct), median(cv_straight), median(ct_straight));
  EXPECT_GT(median(cv), 0.3) << "the constant-velocity model's known error in the curves";
  EXPECT_LE(median(ct), 0.5 * median(cv));
  EXPECT_LT(median(ct_straight), median(cv_straight) + 0.05);
}

TEST(TargetFilter, RejectsSpuriousDetections) {
  const RunResult clean = run(5, 0);
  const RunResult dirty = run(5, 7);  // one in seven detections is 2-4 m off
  EXPECT_GT(dirty.stats.outliers, 2 * 40 * 30 / 7 * 9 / 10);
  EXPECT_EQ(dirty.stats.initialisations, 1);
  EXPECT_LT(dirty.p_rms, clean.p_rms * 1.3 + 0.01);
  EXPECT_LT(dirty.p_max, 0.4);
}

TEST(TargetFilter, RestartsOnAPersistentJumpAndTimesOut) {
  const TargetFilterParams p = params();
  TargetFilter f(p);
  double t = 0;
  for (; t < 2.0; t += 0.025) f.update({t, 0, Eigen::Vector2d(1.0, 2.0), 0.1});
  EXPECT_NEAR((f.step(t).p_world_m - Eigen::Vector2d(1, 2)).norm(), 0, 0.01);
  // The pattern really is elsewhere (the first detection was another object).
  int restarts_before = static_cast<int>(f.stats().initialisations);
  for (int i = 0; i < p.reinit_after_rejections; ++i, t += 0.025) {
    f.update({t, 1, Eigen::Vector2d(8.0, -3.0), 0.1});
  }
  EXPECT_EQ(f.stats().initialisations, restarts_before + 1);
  EXPECT_NEAR((f.step(t).p_world_m - Eigen::Vector2d(8, -3)).norm(), 0, 0.05);
  // Stale and invalid observations are counted and ignored.
  EXPECT_EQ(f.update({t - 1.0, 0, Eigen::Vector2d(0, 0), 0.1}), UpdateResult::kRejectedStale);
  EXPECT_EQ(f.update({t, 0, Eigen::Vector2d(NAN, 0), 0.1}), UpdateResult::kRejectedInvalid);
  EXPECT_EQ(f.update({t, 0, Eigen::Vector2d(0, 0), 0.0}), UpdateResult::kRejectedInvalid);
  EXPECT_EQ(f.stats().stale, 1);
  EXPECT_EQ(f.stats().invalid, 2);
  // Nothing for longer than the timeout: invalid, and the next detection restarts.
  EXPECT_TRUE(f.step(t + 0.5 * p.timeout_s).valid);
  EXPECT_FALSE(f.step(t + 1.5 * p.timeout_s).valid);
  EXPECT_EQ(f.update({t + 1.6 * p.timeout_s, 0, Eigen::Vector2d(20, 20), 0.1}),
            UpdateResult::kInitialised);
}

TEST(TargetFilter, ObservationFromARelativeDetection) {
  // MAV at world (ENU) (5, 6, 8); ground NED to world ENU swaps x/y and flips z.
  Eigen::Matrix3d R_world_ground;
  R_world_ground << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const TargetObservation o =
      observation_from_relative(3.0, 1, Eigen::Vector3d(2.0, -1.0, 6.3), Eigen::Vector3d(5, 6, 8),
                                R_world_ground, 4.0, params());
  EXPECT_EQ(o.camera_id, 1);
  EXPECT_DOUBLE_EQ(o.stamp_s, 3.0);
  EXPECT_NEAR(o.p_world_m.x(), 5 - 1.0, 1e-12);  // east = NED y
  EXPECT_NEAR(o.p_world_m.y(), 6 + 2.0, 1e-12);  // north = NED x
  EXPECT_NEAR(o.sigma_m, 0.05 + 0.01 * 4.0, 1e-12);
}

}  // namespace

namespace {

TEST(EstimationParams, RepositoryFileHoldsTheValuesTheseTestsUse) {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  ASSERT_NE(source, nullptr);
  const auto file = autonomy::estimation::load_estimation_params(
      std::string(source) + "/models/autonomy/estimation.yaml");
  const auto p = params();
  EXPECT_EQ(file.target.accel_psd_m2_s3, p.accel_psd_m2_s3);
  EXPECT_EQ(file.target.sigma_base_m, p.sigma_base_m);
  EXPECT_EQ(file.target.sigma_per_m, p.sigma_per_m);
  EXPECT_EQ(file.target.gate_chi2, p.gate_chi2);
  EXPECT_EQ(file.target.reinit_after_rejections, p.reinit_after_rejections);
  EXPECT_EQ(file.target.timeout_s, p.timeout_s);
  EXPECT_EQ(file.target.constant_turn, p.constant_turn);
  EXPECT_EQ(file.target.turn_rate_time_constant_s, p.turn_rate_time_constant_s);
  EXPECT_EQ(file.target.turn_rate_max_rad_s, p.turn_rate_max_rad_s);
  EXPECT_EQ(file.target.turn_rate_baseline_s, p.turn_rate_baseline_s);
  EXPECT_EQ(file.target.turn_min_speed_m_s, p.turn_min_speed_m_s);
  EXPECT_EQ(file.height.window, 9);
  EXPECT_EQ(file.height.gate_m, 0.3);
  EXPECT_EQ(file.height.min_height_above_pattern_m, 1.0);
}

}  // namespace
