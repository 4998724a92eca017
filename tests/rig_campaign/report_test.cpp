// The report of a fabricated 100-run campaign against tallies counted by the
// test from the files it wrote: pass rates, Wilson intervals, failing runs with
// their commands, JUnit test cases.
#include "rig/campaign/report.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>

#include "fabricated_campaign.hpp"

namespace {

using namespace campaign_test;
using ::testing::HasSubstr;

int occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

void expect_rates(const nlohmann::json& rates, const std::map<std::string, Tally>& tallies) {
  ASSERT_EQ(rates.size(), tallies.size());
  for (const auto& g : rates) {
    const auto& t = tallies.at(g["name"].get<std::string>());
    EXPECT_EQ(g["runs"], t.runs) << g;
    EXPECT_EQ(g["passed"], t.passed) << g;
    const auto w = rig::campaign::wilson_interval(t.passed, t.runs);
    EXPECT_DOUBLE_EQ(g["wilson95"][0].get<double>(), w.lo);
    EXPECT_DOUBLE_EQ(g["wilson95"][1].get<double>(), w.hi);
  }
}

TEST(Report, AgreesWithTheRunsFiles) {
  const auto f = fabricate_campaign(fresh_dir("report"), 100);
  const rig::campaign::CampaignDir dir(f.dir);
  const auto sum = rig::campaign::write_report(dir, {"/opt/rig", {}});
  EXPECT_EQ(sum.counts.runs, 100);
  EXPECT_EQ(sum.counts.done, 100);
  EXPECT_EQ(sum.counts.failed, f.failed);
  const auto summary = nlohmann::json::parse(read_text(f.dir / "report/summary.json"));
  EXPECT_EQ(summary["failed"], f.failed);
  expect_rates(summary["per_scenario"], f.per_scenario);
  expect_rates(summary["per_fault_kind"], f.per_kind);

  // One reproducing command per failing run, in Markdown and HTML.
  const std::string md = read_text(f.dir / "report/report.md");
  EXPECT_EQ(occurrences(md, "/opt/rig run "), f.failed);
  EXPECT_EQ(occurrences(read_text(f.dir / "report/report.html"), "/opt/rig run "), f.failed);
  EXPECT_THAT(md, HasSubstr("| c1_landing_wind | " +
                            std::to_string(f.per_scenario.at("c1_landing_wind").runs)));
  EXPECT_THAT(md, HasSubstr("touchdown_offset_m = 0.5 outside [-inf, 0.35]"));
  EXPECT_THAT(md, HasSubstr("expected landed, got timeout"));

  // JUnit: one test case per run, the failures marked.
  const std::string junit = read_text(f.dir / "report/junit.xml");
  EXPECT_EQ(occurrences(junit, "<testcase "), 100);
  EXPECT_EQ(occurrences(junit, "<failure "), f.failed);
  EXPECT_THAT(junit, HasSubstr("tests=\"100\" failures=\"" + std::to_string(f.failed) + "\""));
  EXPECT_EQ(occurrences(read_text(f.dir / "report/runs.csv"), "\n"), 101);
}

TEST(Report, RunsNotDoneAreListedAndSkippedInJunit) {
  const auto f = fabricate_campaign(fresh_dir("report-pending"), 10);
  const rig::campaign::CampaignDir dir(f.dir);
  const auto runs = dir.runs();
  fs::remove(runs[3].folder.dir() / "run.json");  // killed before the end
  const auto sum = rig::campaign::write_report(dir, {"/opt/rig", {}});
  EXPECT_EQ(sum.counts.done, 9);
  EXPECT_EQ(sum.counts.interrupted, 1);
  EXPECT_THAT(read_text(f.dir / "report/report.md"), HasSubstr("| " + runs[3].id));
  EXPECT_EQ(occurrences(read_text(f.dir / "report/junit.xml"), "<skipped "), 1);
}

}  // namespace
