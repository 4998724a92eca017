// The time `rig campaign report` takes for a fabricated 100-run campaign
// folder: the tables, JUnit and CSV alone, and with the matplotlib plots.
//   build/bench/bench_campaign_report
#include <benchmark/benchmark.h>

#include "fabricated_campaign.hpp"
#include "rig/campaign/report.hpp"

namespace {

void BM_Report100Runs(benchmark::State& state, bool plots) {
  const auto f = campaign_test::fabricate_campaign(campaign_test::fresh_dir("bench"), 100);
  const rig::campaign::CampaignDir dir(f.dir);
  const campaign_test::fs::path script =
      plots ? campaign_test::kSource / "scripts/plot_campaign.py" : campaign_test::fs::path();
  for (auto _ : state) {
    const auto sum = rig::campaign::write_report(dir, {"rig", script});
    benchmark::DoNotOptimize(sum.counts.failed);
    if (plots && !sum.plot_problem.empty()) state.SkipWithError(sum.plot_problem.c_str());
  }
}

BENCHMARK_CAPTURE(BM_Report100Runs, tables, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Report100Runs, with_plots, true)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
