// Solve times with the paper's limits (Table 4, normal mode): one axis
// time-optimal, and three axes synchronised. Besides Google Benchmark's mean
// per iteration, each solve is timed on its own and the median and p99 over
// all solves are reported as counters (median_us, p99_us).
//
//   build/bench/autonomy_planning_benchmark --benchmark_repetitions=5
//     --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "autonomy/planning/axis_solver.hpp"
#include "autonomy/planning/trajectory.hpp"

namespace autonomy::planning {
namespace {

Limits3 paper_limits() {
  Limits3 l;
  l.axis[0] = AxisLimits::symmetric(8.33, 4.73, 5.0);
  l.axis[1] = l.axis[0];
  l.axis[2] = AxisLimits::symmetric(1.0, 10.0, 50.0);
  return l;
}

// Flight-like instances: positions in the arena, moving starts, mostly static targets.
std::vector<std::pair<State3, State3>> instances(std::size_t n) {
  std::mt19937_64 rng(2017);
  auto u = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  const Limits3 lim = paper_limits();
  std::vector<std::pair<State3, State3>> out;
  for (std::size_t i = 0; i < n; ++i) {
    State3 s, t;
    for (std::size_t k = 0; k < kAxes; ++k) {
      const AxisLimits& l = lim.axis[k];
      const double span = k < 2 ? 45.0 : 8.0;
      s.axis[k] = {u(-span, span), u(0.8 * l.v_min, 0.8 * l.v_max),
                   u(0.8 * l.a_min, 0.8 * l.a_max)};
      t.axis[k] = {u(-span, span), i % 4 == 0 ? u(0.5 * l.v_min, 0.5 * l.v_max) : 0.0, 0.0};
    }
    out.emplace_back(s, t);
  }
  return out;
}

template <class Solve>
void run(benchmark::State& state, Solve&& solve) {
  const auto cases = instances(4096);
  std::vector<double> us;
  us.reserve(1 << 20);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& c = cases[i++ % cases.size()];
    const auto t0 = std::chrono::steady_clock::now();
    solve(c.first, c.second);
    const auto t1 = std::chrono::steady_clock::now();
    if (us.size() < us.capacity())
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::sort(us.begin(), us.end());
  if (!us.empty()) {
    state.counters["median_us"] = us[us.size() / 2];
    state.counters["p99_us"] = us[us.size() * 99 / 100];
  }
}

void BM_OneAxisTimeOptimal(benchmark::State& state) {
  const Limits3 lim = paper_limits();
  run(state, [&](const State3& s, const State3& t) {
    AxisProfile p;
    benchmark::DoNotOptimize(solve_time_optimal(s.axis[0], t.axis[0], lim.axis[0], p));
    benchmark::DoNotOptimize(p);
  });
}
BENCHMARK(BM_OneAxisTimeOptimal);

void BM_ThreeAxisSynchronized(benchmark::State& state) {
  const Limits3 lim = paper_limits();
  run(state, [&](const State3& s, const State3& t) {
    Trajectory tr;
    benchmark::DoNotOptimize(plan_synchronized(s, t, lim, tr));
    benchmark::DoNotOptimize(tr);
  });
}
BENCHMARK(BM_ThreeAxisSynchronized);

}  // namespace
}  // namespace autonomy::planning
