// Three-axis planning: synchronised arrival, interception of a moving target.
#include "autonomy/planning/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "autonomy/planning/axis_solver.hpp"
#include "planner_checks.hpp"

namespace autonomy::planning {
namespace {

using testing::env_or;
using testing::final_error;
using testing::limit_excess;

Limits3 paper_limits() {
  Limits3 l;
  l.axis[0] = AxisLimits::symmetric(8.33, 4.73, 5.0);
  l.axis[1] = l.axis[0];
  l.axis[2] = AxisLimits::symmetric(1.0, 10.0, 50.0);
  return l;
}

State3 random_state(std::mt19937_64& rng, const Limits3& lim, double span, double motion) {
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  State3 s;
  for (std::size_t k = 0; k < kAxes; ++k) {
    const AxisLimits& l = lim.axis[k];
    s.axis[k] = {u(-span, span), motion * u(l.v_min, l.v_max), motion * u(l.a_min, l.a_max)};
  }
  return s;
}

TEST(Trajectory, SynchronizedAxesArriveTogether) {
  std::mt19937_64 rng(env_or("HILRIG_PLANNER_SEED", 1));
  const Limits3 lim = paper_limits();
  int synced = 0, total = 0;
  for (int c = 0; c < 2000; ++c) {
    const State3 start = random_state(rng, lim, 40.0, 0.8);
    State3 target = random_state(rng, lim, 40.0, c % 3 == 0 ? 0.3 : 0.0);
    for (auto& a : target.axis) a.a = 0.0;  // hover-like targets with some velocity
    Trajectory tr;
    const Status s = plan_synchronized(start, target, lim, tr);
    ++total;
    // A common duration past every axis's blocked intervals always exists.
    ASSERT_TRUE(s.ok()) << "case " << c << ": " << s.message;
    ASSERT_TRUE(tr.synchronized);
    ++synced;
    Trajectory opt;
    ASSERT_TRUE(plan_time_optimal(start, target, lim, opt).ok());
    EXPECT_GE(tr.duration, opt.duration - 1e-12);
    for (std::size_t k = 0; k < kAxes; ++k) {
      EXPECT_NEAR(tr.axes[k].duration(), tr.duration, 1e-8 * tr.duration)
          << "case " << c << " axis " << k;
      EXPECT_LE(final_error(tr.axes[k], target.axis[k]), 1e-8) << "case " << c << " axis " << k;
      EXPECT_LE(limit_excess(tr.axes[k], lim.axis[k]), 1e-9) << "case " << c << " axis " << k;
    }
    // At the common arrival every axis is at its target.
    const State3 end = tr.state_at(tr.duration);
    for (std::size_t k = 0; k < kAxes; ++k) EXPECT_NEAR(end.axis[k].p, target.axis[k].p, 1e-8);
  }
  std::printf("synchronised %d of %d\n", synced, total);
  EXPECT_EQ(synced, total);
}

// Axis x (falling at 1.8 m/s towards a target passing at 8.6 m/s, 31.7 m
// below) arrives in 5.81 s at best; it can also take up to about 7.96 s, or
// from about 11.37 s on (overshooting and coming back), but nothing in
// between. With y needing 8-9.5 s the pace falls into that blocked interval:
// the synchronisation must raise it past it, not give up.
TEST(Trajectory, SynchronizationRaisesThePacePastABlockedInterval) {
  Limits3 lim;
  lim.axis[0] = {2.81, -9.93, 0.65, -1.27, 13.12};
  lim.axis[1] = AxisLimits::symmetric(1.0, 1.0, 1.0);
  lim.axis[2] = lim.axis[1];
  State3 start, target;
  start.axis[0] = {20.032, -1.804, -0.462};
  target.axis[0] = {-11.661, -8.620, 0.0};
  AxisProfile x;
  EXPECT_EQ(solve_with_duration(start.axis[0], target.axis[0], lim.axis[0], 9.0, x).result,
            Result::kSyncInfeasible);
  for (double y : {6.0, 7.46}) {
    target.axis[1].p = y;  // y's minimum: y + 2 s
    Trajectory tr;
    const Status s = plan_synchronized(start, target, lim, tr);
    ASSERT_TRUE(s.ok()) << s.message;
    EXPECT_TRUE(tr.synchronized);
    EXPECT_GT(tr.duration, 11.0);
    EXPECT_LT(tr.duration, 11.5);
    for (std::size_t k = 0; k < kAxes; ++k) {
      EXPECT_NEAR(tr.axes[k].duration(), tr.duration, 1e-9 * tr.duration);
      EXPECT_LE(final_error(tr.axes[k], target.axis[k]), 1e-8) << "axis " << k;
      EXPECT_LE(limit_excess(tr.axes[k], lim.axis[k]), 1e-9) << "axis " << k;
    }
  }
}

// A straight move: slowing the short axis makes the path (nearly) a line.
TEST(Trajectory, SynchronizedRestToRestFliesStraight) {
  const Limits3 lim = paper_limits();
  State3 start, target;
  target.axis[0].p = 40.0;
  target.axis[1].p = 10.0;
  Trajectory tr;
  ASSERT_TRUE(plan_synchronized(start, target, lim, tr).ok());
  double worst = 0.0;
  for (double t = 0.0; t <= tr.duration; t += 0.05) {
    const State3 s = tr.state_at(t);
    // Distance from the line through start and target.
    worst = std::max(worst, std::abs(s.axis[1].p - 0.25 * s.axis[0].p) / std::sqrt(1.0 + 0.0625));
  }
  EXPECT_LT(worst, 1.0);
  Trajectory opt;
  ASSERT_TRUE(plan_time_optimal(start, target, lim, opt).ok());
  double worst_opt = 0.0;
  for (double t = 0.0; t <= opt.duration; t += 0.05) {
    const State3 s = opt.state_at(t);
    worst_opt = std::max(worst_opt, std::abs(s.axis[1].p - 0.25 * s.axis[0].p) / std::sqrt(1.0625));
  }
  EXPECT_GT(worst_opt, 2.0 * worst);
}

TEST(Trajectory, InterceptMeetsTheMovingTargetWithItsVelocity) {
  std::mt19937_64 rng(env_or("HILRIG_PLANNER_SEED", 1) + 1);
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const Limits3 lim = paper_limits();
  int met = 0;
  for (int c = 0; c < 1000; ++c) {
    const State3 start = random_state(rng, lim, 40.0, 0.5);
    const double heading = u(-M_PI, M_PI);
    const double speed = u(0.0, 4.17);  // the vehicle's 15 km/h
    const std::array<double, 3> pt{u(-40, 40), u(-40, 40), 1.7};
    const std::array<double, 3> vt{speed * std::cos(heading), speed * std::sin(heading), 0.0};
    Trajectory tr;
    const Status s = plan_intercept(start, pt, vt, lim, tr);
    if (s.result == Result::kSyncInfeasible) continue;
    ASSERT_TRUE(s.ok()) << s.message;
    ++met;
    const State3 end = tr.state_at(tr.duration);
    for (std::size_t k = 0; k < kAxes; ++k) {
      EXPECT_NEAR(end.axis[k].p, pt[k] + vt[k] * tr.duration, 1e-7) << "case " << c;
      EXPECT_NEAR(end.axis[k].v, vt[k], 1e-8) << "case " << c;
      EXPECT_NEAR(end.axis[k].a, 0.0, 1e-8) << "case " << c;
      EXPECT_LE(limit_excess(tr.axes[k], lim.axis[k]), 1e-9) << "case " << c;
    }
  }
  EXPECT_GE(met, 990);
}

// Interception is as early as the limits allow: no earlier meeting time
// passes the per-axis time-optimal test against the moved target.
TEST(Trajectory, InterceptIsNoLaterThanTheFirstFeasibleMeeting) {
  const Limits3 lim = paper_limits();
  State3 start;  // hovering at the origin
  const std::array<double, 3> pt{20.0, 0.0, 0.0};
  const std::array<double, 3> vt{4.17, 0.0, 0.0};
  Trajectory tr;
  ASSERT_TRUE(plan_intercept(start, pt, vt, lim, tr).ok());
  // Brute force over meeting times: the earliest T at which reaching
  // (pt + vt T, vt, 0) takes no more than T.
  double first = -1.0;
  for (double T = 0.0; T < 60.0; T += 0.001) {
    AxisProfile p;
    ASSERT_TRUE(
        solve_time_optimal(start.axis[0], {pt[0] + vt[0] * T, vt[0], 0.0}, lim.axis[0], p).ok());
    if (p.duration() <= T) {
      first = T;
      break;
    }
  }
  ASSERT_GT(first, 0.0);
  EXPECT_NEAR(tr.duration, first, 0.0015);
}

}  // namespace
}  // namespace autonomy::planning
