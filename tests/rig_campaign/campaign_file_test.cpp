// Campaign files: the matrix they expand to, and every kind of mistake
// rejected with the file, the line and the key (the lines are those of the
// texts written here).
#include "rig/campaign/campaign_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "campaign_test_support.hpp"
#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/campaign/run_spec.hpp"
#include "rig/faults/fault_kind.hpp"

namespace {

using namespace campaign_test;
using firmware_bridge::params::ParameterError;
using rig::campaign::CampaignFile;
using ::testing::HasSubstr;

const fs::path kModels = kSource / "models";

// Line 1 is "name: t"; the fault of the set "gust" is on line 12, its latency on 17.
const std::string kGood = R"(name: t
seed: 5
defaults:
  camera_scale: 0.5
  expect: survived
entries:
  - name: matrix
    scenarios: [c1_landing, c1_landing_faults]
    fault_sets:
      - name: gust
        faults:
          - {device: world/wind, kind: wind_gust, at_s: {uniform: [1, 3]}, duration_s: 2, gust_world_m_s: [0, 3, 0], rise_time_s: 1}
      - name: latency
        faults:
          - device: mav1/fc
            kind: serial_latency
            latency_s: {choice: [0.01, 0.02, 0.03]}
            at_s: 2
    samples: 3
    seeds: {from: 1, to: 2}
    camera_scale: [0.25, 0.5]
  - name: plain
    scenario: c1_landing
    seeds: [7]
    time_limit_s: 5
    expect: landed
    limits: {touchdown_offset_m: {max: 0.35}}
)";

std::string error_of(const std::string& text) {
  const fs::path file = write_text(fresh_dir("file") / "c.yaml", text);
  try {
    const auto c = CampaignFile::load(file, kModels);
    rig::campaign::expand(c);
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    const std::string prefix = file.string() + ":";
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << "names the file first: " << what;
    return what.substr(what.rfind(prefix, 0) == 0 ? prefix.size() : 0);
  }
  ADD_FAILURE() << "no error for\n" << text;
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(CampaignFile, ExpandsTheMatrixOfEveryEntry) {
  const fs::path file = write_text(fresh_dir("matrix") / "c.yaml", kGood);
  const auto c = CampaignFile::load(file, kModels);
  ASSERT_EQ(c.entries.size(), 2u);
  EXPECT_EQ(c.entries[0].fault_sets[0].kinds, std::vector<std::string>{"wind_gust"});
  const auto runs = rig::campaign::expand(c);
  // matrix: 2 scenarios x 2 sets x 3 samples x 2 seeds x 2 scales = 48; plain: 1.
  ASSERT_EQ(runs.size(), 49u);
  EXPECT_EQ(runs.back().entry, "plain");
  EXPECT_EQ(runs.back().camera_scale, 0.5);  // from defaults
  EXPECT_EQ(runs.back().expect, rig::campaign::Expectation::landed);
  EXPECT_EQ(runs.back().seed, 7u);
  EXPECT_THAT(runs.back().scenario_yaml, HasSubstr("value: 5"));  // time limit, range kept
  // c1_landing_faults keeps its own six faults and gets the set's one after them.
  std::size_t with_own = 0;
  for (const auto& r : runs) {
    const YAML::Node faults = YAML::Load(r.scenario_yaml)["faults"];
    if (r.scenario == "c1_landing_faults") {
      ++with_own;
      ASSERT_EQ(faults.size(), 7u);
      EXPECT_EQ(faults[0]["kind"].Scalar(), "baro_drift_ramp");
      EXPECT_EQ(r.fault_kinds.size(), 6u);  // the set's kind is one of its own six
    } else if (r.entry == "matrix") {
      ASSERT_EQ(faults.size(), 1u);
      EXPECT_EQ(r.fault_kinds, std::vector<std::string>{faults[0]["kind"].Scalar()});
    }
  }
  EXPECT_EQ(with_own, 24u);
}

TEST(CampaignFile, UnknownKeysNameTheirLine) {
  EXPECT_THAT(error_of(replaced(kGood, "    samples: 3", "    sample: 3")),
              HasSubstr("19: entries[0].sample: expected one of the keys"));
  EXPECT_THAT(error_of(replaced(kGood, "seed: 5", "seeds: 5")), HasSubstr("2: seeds: expected"));
  EXPECT_THAT(error_of(replaced(kGood, "latency_s: {choice", "latency: {choice")),
              HasSubstr("17: entries[0].fault_sets[1].faults[0].latency: expected one of the keys "
                        "of a serial_latency fault"));
}

TEST(CampaignFile, UnknownFaultKindsAndDevicesAreRejected) {
  EXPECT_THAT(error_of(replaced(kGood, "kind: wind_gust", "kind: wind_gusts")),
              HasSubstr("12: entries[0].fault_sets[0].faults[0].kind: expected one of the fault "
                        "kinds gnss_drift_scale"));
  EXPECT_THAT(error_of(replaced(kGood, "device: mav1/fc", "device: mav1/gnss")),
              HasSubstr("15: entries[0].fault_sets[1].faults[0].device: expected a device "
                        "serial_latency acts on: <vehicle>/fc, <vehicle>/feet"));
  // A vehicle the scenario does not have: found by loading the composed scenario.
  EXPECT_THAT(error_of(replaced(kGood, "device: mav1/fc", "device: mav9/fc")),
              HasSubstr("15: entries[0].fault_sets[1].faults[0].device: expected a vehicle id"));
}

TEST(CampaignFile, BadRangesAreRejected) {
  EXPECT_THAT(error_of(replaced(kGood, "uniform: [1, 3]", "uniform: [3, 1]")),
              HasSubstr("12: entries[0].fault_sets[0].faults[0].at_s.uniform: expected a range "
                        "[lo, hi] with lo <= hi"));
  // The high end of a range outside the kind's parameter range.
  EXPECT_THAT(error_of(replaced(kGood, "choice: [0.01, 0.02, 0.03]", "choice: [0.01, 11]")),
              HasSubstr("15: entries[0].fault_sets[1].faults[0].latency_s: expected a number in "
                        "[0, 10], got 11"));
  EXPECT_THAT(error_of(replaced(kGood, "to: 2}", "to: 0}")), HasSubstr("20: entries[0].seeds.to"));
  EXPECT_THAT(error_of(replaced(kGood, "camera_scale: [0.25, 0.5]", "camera_scale: [0.25, 2]")),
              HasSubstr("21: entries[0].camera_scale[1]: expected a camera scale in [0.05, 1]"));
  EXPECT_THAT(error_of(replaced(kGood, "{max: 0.35}", "{min: 1, max: 0.35}")),
              HasSubstr("27: entries[1].limits.touchdown_offset_m.max: expected a max >= min"));
}

TEST(CampaignFile, OtherMistakesAreRejected) {
  EXPECT_THAT(error_of(replaced(kGood, "expect: landed", "expect: land")),
              HasSubstr("26: entries[1].expect: expected one of landed, completed"));
  EXPECT_THAT(error_of(replaced(kGood, "scenario: c1_landing\n", "scenario: c1_lnding\n")),
              HasSubstr("23: entries[1].scenario: expected a scenario name"));
  EXPECT_THAT(error_of(replaced(kGood, "limits: {touchdown_offset_m", "limits: {offset_m")),
              HasSubstr("27: entries[1].limits.offset_m: expected one of the keys"));
  EXPECT_THAT(error_of(replaced(kGood, "  - name: plain", "  - name: matrix")),
              HasSubstr("22: entries[1].name: expected an entry name not used before"));
  // GNSS faults need the realistic sensors of the scenario (c1_landing_ideal has ideal ones).
  EXPECT_THAT(error_of(replaced(replaced(kGood,
                                         "{device: world/wind, kind: wind_gust, at_s: {uniform: "
                                         "[1, 3]}, duration_s: 2, gust_world_m_s: [0, 3, 0], "
                                         "rise_time_s: 1}",
                                         "{device: mav1/gnss, kind: gnss_outage, at_s: 1}"),
                                "scenarios: [c1_landing, c1_landing_faults]",
                                "scenarios: [c1_landing_ideal, c1_landing_faults]")),
              HasSubstr("12: entries[0].fault_sets[0].faults[0].kind: expected a kind that acts "
                        "on the sensor error models only with `sensors: realistic`"));
  EXPECT_THAT(error_of(replaced(kGood, "    time_limit_s: 5", "    overrides: {vehicles: []}")),
              HasSubstr("25: entries[1].overrides.vehicles: expected a scenario key other than"));
}

}  // namespace

namespace {

// The shipped campaigns: the sweep has every kind of the fault table on c1_landing, the goal
// campaign is 200 half-resolution c1_landing runs with faults.
TEST(ShippedCampaigns, TheFaultSweepHasEveryFaultKindOnC1Landing) {
  const auto c = CampaignFile::load(kSource / "models/campaigns/fault_sweep.yaml", kModels);
  std::set<std::string> kinds;
  for (const auto& r : rig::campaign::expand(c)) {
    EXPECT_EQ(r.camera_scale, 0.5);
    if (r.scenario == "c1_landing") kinds.insert(r.fault_kinds.begin(), r.fault_kinds.end());
  }
  for (const auto& k : rig::faults::fault_kinds())
    EXPECT_EQ(kinds.count(std::string(k.name)), 1u) << k.name << " is not in the sweep";
}

TEST(ShippedCampaigns, TheGoalCampaignIs200HalfResolutionLandingsWithFaults) {
  const auto c = CampaignFile::load(kSource / "models/campaigns/c1_landing_200.yaml", kModels);
  const auto runs = rig::campaign::expand(c);
  ASSERT_EQ(runs.size(), 200u);
  for (const auto& r : runs) {
    EXPECT_EQ(r.camera_scale, 0.5);
    EXPECT_EQ(r.clock, "lockstep");
    EXPECT_EQ(r.expect, rig::campaign::Expectation::landed);
    EXPECT_GE(r.fault_kinds.size(), 5u) << r.entry;
    EXPECT_THAT(r.scenario, ::testing::StartsWith("c1_landing"));
  }
}

}  // namespace
