#pragma once
// Property checks over seeded random instances, shared by the unit suite
// (small counts) and the slow suite (the counts the issue asks for).
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <sstream>

#include "autonomy/planning/axis_solver.hpp"
#include "autonomy/planning/trajectory.hpp"
#include "lp_feasibility.hpp"
#include "planner_checks.hpp"

namespace autonomy::planning::testing {

//! Solves `cases` random instances time-optimally (and, with_duration,
//! stretched by a random factor up to 2): final state within 1e-8 (relative
//! beyond 100 m of travel), no limit exceeded by more than 1e-9 after the
//! braking phases, every case solved or reported infeasible with a reason.
inline void run_random(long cases, unsigned long seed, bool with_duration) {
  std::mt19937_64 rng(seed);
  std::map<Result, long> outcomes;
  double worst_err = 0.0, worst_excess = 0.0;
  long failures = 0;
  for (long c = 0; c < cases; ++c) {
    const auto in = random_instance(rng);
    AxisProfile prof;
    const Status s = solve_time_optimal(in.start, in.target, in.lim, prof);
    ++outcomes[s.result];
    auto describe = [&] {
      std::ostringstream o;
      o.precision(17);
      o << "case " << c << ": " << s.message << "\n  start " << in.start.p << " " << in.start.v
        << " " << in.start.a << " target " << in.target.p << " " << in.target.v << " "
        << in.target.a << " lim " << in.lim.v_max << " " << in.lim.v_min << " " << in.lim.a_max
        << " " << in.lim.a_min << " " << in.lim.j_max;
      return o.str();
    };
    if (!s.ok()) {
      if (s.result != Result::kTargetInfeasible || s.message.empty()) {
        if (++failures <= 10) ADD_FAILURE() << describe();
      }
      continue;
    }
    // Final state within 1e-8, relative beyond 100 m of travel (double precision).
    const double err = final_error(prof, in.target) / std::max(1.0, testing::travel(prof) / 100.0);
    const double excess = limit_excess(prof, in.lim);
    worst_err = std::max(worst_err, err);
    worst_excess = std::max(worst_excess, excess);
    if (err > 1e-8 || excess > 1e-9) {
      if (++failures <= 10)
        ADD_FAILURE() << describe() << "\n  error " << err << " excess " << excess;
    }
    if (with_duration) {
      // Stretch by a random factor: the paper's slowed-down profile.
      const double T = prof.duration() * std::uniform_real_distribution<double>(1.0, 2.0)(rng);
      AxisProfile slow;
      const Status ss = solve_with_duration(in.start, in.target, in.lim, T, slow);
      ++outcomes[ss.ok() ? Result::kOk : ss.result];
      if (ss.ok() &&
          (std::abs(slow.duration() - T) > 1e-8 * T ||
           final_error(slow, in.target) > 1e-8 * std::max(1.0, testing::travel(slow) / 100.0) ||
           limit_excess(slow, in.lim) > 1e-9)) {
        if (++failures <= 10) {
          ADD_FAILURE() << describe() << "\n  stretched to " << T << ": duration "
                        << slow.duration() << " error " << final_error(slow, in.target)
                        << " excess " << limit_excess(slow, in.lim);
        }
      }
    }
  }
  for (auto& [r, n] : outcomes) std::printf("%s: %ld\n", to_string(r), n);
  std::printf("worst final error %.3g, worst limit excess %.3g\n", worst_err, worst_excess);
  EXPECT_EQ(failures, 0) << "of " << cases;
}

// Time-optimality against an independent discretised minimum-time search:
// with the duration T split into N equal steps of piecewise-constant jerk in
// [-j_max, j_max], reaching the target within the velocity and acceleration
// limits (checked at step boundaries, and thirds of steps for the velocity) is a linear feasibility
// problem. If the planner were slower than optimal by more than the search's resolution, the LP
// would be feasible at a shorter T than the planner's. Can piecewise-constant jerk over N steps
// reach `target` in time T?
inline Lp reachable(const AxisState& s0, const AxisState& sf, const AxisLimits& lim, double T,
                    int N) {
  const double h = T / N;
  const double J = lim.j_max;
  // Jerk j_i = J (u_i - 1), u_i in [0, 2]. State at step k is free motion plus
  // sum over i < k of j_i times the response to a unit jerk step i.
  std::vector<LinearRow> rows;
  // (p, v, a) at time t of a unit jerk during step i.
  auto response = [&](int i, double t, double out[3]) {
    const double t_i = i * h;
    const double in = std::clamp(t - t_i, 0.0, h);  // part of the step before t
    const double tau = std::max(0.0, t - t_i - h);  // time after the step ends
    out[2] = in;
    out[1] = in * in / 2.0 + in * tau;
    out[0] = in * in * in / 6.0 + in * in / 2.0 * tau + in * tau * tau / 2.0;
  };
  auto add_rows = [&](double t, int q, double lo, double hi, bool equal) {  // q: 0 p, 1 v, 2 a
    const double free[3] = {s0.p + s0.v * t + s0.a * t * t / 2.0, s0.v + s0.a * t, s0.a};
    LinearRow r;
    r.coef.assign(N + N, 0.0);
    double offset = free[q];  // with j = J (u - 1): sum resp * J * u - sum resp * J
    for (int i = 0; i < N; ++i) {
      double resp[3];
      response(i, t, resp);
      r.coef[i] = resp[q] * J;
      offset -= resp[q] * J;
    }
    if (equal) {
      r.rhs = hi - offset;
      r.equality = true;
      rows.push_back(r);
      return;
    }
    r.rhs = hi - offset;
    rows.push_back(r);
    for (double& c : r.coef) c = -c;
    r.rhs = -(lo - offset);
    rows.push_back(r);
  };
  // The velocity is cubic inside a step: look at thirds of steps too, so that
  // a dip beyond the limit between the checks stays far below the resolution.
  for (int k = 0; k < 3 * N; ++k) {
    if (k > 0) add_rows(k * h / 3.0, 1, lim.v_min, lim.v_max, false);
  }
  for (int k = 1; k < N; ++k) add_rows(k * h, 2, lim.a_min, lim.a_max, false);
  add_rows(T, 0, sf.p, sf.p, true);
  add_rows(T, 1, sf.v, sf.v, true);
  add_rows(T, 2, sf.a, sf.a, true);
  for (int i = 0; i < N; ++i) {  // u_i <= 2 as u_i + w_i = 2
    LinearRow r;
    r.coef.assign(N + N, 0.0);
    r.coef[i] = 1.0;
    r.coef[N + i] = 1.0;
    r.rhs = 2.0;
    r.equality = true;
    rows.push_back(r);
  }
  return lp_feasible(rows, N + N);
}

inline void check_optimality(long cases, unsigned long seed) {
  std::mt19937_64 rng(seed);
  const int N = 24;
  const double resolution = 0.03;  // relative (a step of T / N is 4.2 %)
  long checked = 0, sane = 0, unknown = 0;
  for (long c = 0; checked < cases && c < 20 * cases; ++c) {
    const auto in = random_instance(rng, false);
    AxisProfile prof;
    if (!solve_time_optimal(in.start, in.target, in.lim, prof).ok()) continue;
    if (prof.brake_count > 0 || prof.duration() < 1e-3) continue;
    ++checked;
    const double T = prof.duration();
    const testing::Lp shorter = reachable(in.start, in.target, in.lim, T * (1.0 - resolution), N);
    unknown += shorter == Lp::kUnknown ? 1 : 0;
    EXPECT_NE(shorter, Lp::kFeasible)
        << "case " << c << ": the search reaches the target in " << T * (1.0 - resolution)
        << " s, the planner takes " << T << " s";
    // The search is not vacuous: 25 % above the optimum it succeeds (short phases need a few steps
    // each).
    sane += reachable(in.start, in.target, in.lim, T * 1.25, N) == Lp::kFeasible ? 1 : 0;
  }
  EXPECT_EQ(checked, cases);
  std::printf("checked %ld, search feasible at 1.25 T in %ld, undecided %ld\n", checked, sane,
              unknown);
  EXPECT_LE(unknown, checked / 100);
  EXPECT_GE(sane, checked * 8 / 10);
}

// Synchronisation over seeded random instances: three axes, each with its own
// random limits, start and (moving, accelerating) target, half of them with
// the paper's limits and flight-like states (the MPC's case, where the
// synchronisation used to give up: "no profile of duration ... with a lowered
// cruise velocity"). plan_synchronized must synchronise every feasible case:
// all axes end at the common duration, final state within 1e-8 (relative
// beyond 100 m of travel), no limit exceeded by more than 1e-9. Then each axis
// is stretched to a random longer duration; where the planner finds no
// profile, the discretised search (reachable, 48 steps) must find none
// either, or the duration is counted as missed.
inline void run_synchronized_random(long cases, unsigned long seed) {
  std::mt19937_64 rng(seed);
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  long failures = 0, synced = 0, infeasible = 0, stretched = 0, blocked = 0, missed = 0;
  auto check_axis = [&](const AxisProfile& p, const AxisState& target, const AxisLimits& lim,
                        double T) {
    const double err = final_error(p, target) / std::max(1.0, travel(p) / 100.0);
    return std::abs(p.duration() - T) <= 1e-9 * std::max(1.0, T) && err <= 1e-8 &&
           limit_excess(p, lim) <= 1e-9;
  };
  for (long c = 0; c < cases; ++c) {
    State3 start, target;
    Limits3 lim;
    const bool paper = c % 2 == 0;
    for (std::size_t k = 0; k < kAxes; ++k) {
      Instance in = random_instance(rng);
      if (paper) {
        in.lim =
            k < 2 ? AxisLimits::symmetric(8.33, 4.73, 5.0) : AxisLimits::symmetric(1.0, 10.0, 50.0);
        const double span = c % 4 == 0 ? 1.0 : (k < 2 ? 20.0 : 3.0);
        in.start = {u(-span, span), 0.9 * u(in.lim.v_min, in.lim.v_max),
                    0.9 * u(in.lim.a_min, in.lim.a_max)};
        in.target = {u(-span, span), 0.0, 0.0};
      }
      start.axis[k] = in.start;
      target.axis[k] = in.target;
      lim.axis[k] = in.lim;
    }
    Trajectory tr;
    const Status s = plan_synchronized(start, target, lim, tr);
    if (s.result == Result::kTargetInfeasible && !s.message.empty()) {
      ++infeasible;
      continue;
    }
    if (!s.ok() || !tr.synchronized) {
      if (++failures <= 10) {
        std::ostringstream o;
        o.precision(17);
        for (std::size_t k = 0; k < kAxes; ++k) {
          o << "\n  " << start.axis[k].p << " " << start.axis[k].v << " " << start.axis[k].a
            << " -> " << target.axis[k].p << " " << target.axis[k].v << " " << target.axis[k].a
            << " lim " << lim.axis[k].v_max << " " << lim.axis[k].v_min << " " << lim.axis[k].a_max
            << " " << lim.axis[k].a_min << " " << lim.axis[k].j_max;
        }
        ADD_FAILURE() << "case " << c << ": " << s.message << o.str();
      }
      continue;
    }
    ++synced;
    for (std::size_t k = 0; k < kAxes; ++k) {
      if (!check_axis(tr.axes[k], target.axis[k], lim.axis[k], tr.duration)) {
        if (++failures <= 10) ADD_FAILURE() << "case " << c << " axis " << k << " synchronised";
      }
      const double T = tr.duration * u(1.0, 2.0);
      AxisProfile slow;
      if (solve_with_duration(start.axis[k], target.axis[k], lim.axis[k], T, slow).ok()) {
        ++stretched;
        if (!check_axis(slow, target.axis[k], lim.axis[k], T) && ++failures <= 10) {
          ADD_FAILURE() << "case " << c << " axis " << k << " stretched to " << T << ": duration "
                        << slow.duration() << ", final error " << final_error(slow, target.axis[k])
                        << ", limit excess " << limit_excess(slow, lim.axis[k]);
        }
      } else if (tr.axes[k].brake_count == 0 &&
                 reachable(start.axis[k], target.axis[k], lim.axis[k], T, 48) == Lp::kFeasible) {
        ++missed;
      } else {
        ++blocked;
      }
    }
  }
  std::printf(
      "synchronised %ld, target infeasible %ld; stretched %ld, no profile %ld (blocked), "
      "%ld missed (the search finds one)\n",
      synced, infeasible, stretched, blocked, missed);
  EXPECT_EQ(failures, 0) << "of " << cases;
  // Known gap: a few stretched durations need a profile with five jerk ramps,
  // which no family here has (docs/planning.md); they stay this rare.
  EXPECT_LE(missed, 3 * cases / 1000 + 1);
}

}  // namespace autonomy::planning::testing
