// Run specifications: folder names are SHA-256 of spec.json (checked against
// coreutils' sha256sum and the FIPS 180-2 test vectors), change exactly when
// the run changes, and sampled parameters are drawn reproducibly in range.
#include "rig/campaign/run_spec.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <set>

#include "campaign_test_support.hpp"
#include "rig/campaign/campaign_file.hpp"
#include "rig/campaign/run_folder.hpp"
#include "rig/campaign/sampling.hpp"
#include "rig/campaign/spec_hash.hpp"

namespace {

using namespace campaign_test;
using rig::campaign::CampaignFile;
using rig::campaign::RunSpec;

std::string sha256sum(const fs::path& file) {
  const std::string command = "sha256sum '" + file.string() + "'";
  FILE* p = ::popen(command.c_str(), "r");
  char out[128] = {};
  const bool ok = p != nullptr && std::fgets(out, sizeof out, p) != nullptr;
  if (p != nullptr) ::pclose(p);
  return ok ? std::string(out).substr(0, 64) : "";
}

TEST(SpecHash, MatchesTheFips180TestVectors) {
  EXPECT_EQ(rig::campaign::sha256_hex("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(rig::campaign::sha256_hex(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(rig::campaign::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

RunSpec sample_spec() {
  RunSpec r;
  r.scenario_yaml = "name: x\nseed: 3\n";
  r.seed = 3;
  r.clock = "lockstep";
  r.camera_scale = 0.5;
  r.entry = "e";
  return r;
}

TEST(SpecHash, TheFolderNameIsTheSha256OfSpecJsonAsSha256sumComputesIt) {
  const RunSpec r = sample_spec();
  const fs::path dir = fresh_dir("hash") / r.id();
  rig::campaign::RunFolder(dir).prepare(r);
  const std::string digest = sha256sum(dir / "spec.json");
  ASSERT_EQ(digest.size(), 64u) << "coreutils' sha256sum is needed";
  EXPECT_EQ(digest.substr(0, 16), r.id());
  EXPECT_EQ(read_text(dir / "scenario.yaml"), r.scenario_yaml);
}

TEST(SpecHash, ChangesWithTheRunAndNotWithItsLabels) {
  const RunSpec base = sample_spec();
  std::set<std::string> ids = {base.id()};
  RunSpec r = base;
  r.seed = 4;
  ids.insert(r.id());
  r = base;
  r.camera_scale = 0.25;
  ids.insert(r.id());
  r = base;
  r.clock = "realtime";
  ids.insert(r.id());
  r = base;
  r.scenario_yaml += "faults: []\n";
  ids.insert(r.id());
  EXPECT_EQ(ids.size(), 5u) << "each change gives a new folder";
  r = base;
  r.entry = "renamed";
  r.fault_set = "other";
  r.expect = rig::campaign::Expectation::landed;
  r.limits.push_back({"touchdown_offset_m", std::nullopt, 0.3});
  EXPECT_EQ(r.id(), base.id()) << "labels and expectations are judged at report time";
}

TEST(Sampling, DrawsAreInRangeReproducibleAndCoverTheChoices) {
  const YAML::Node spec = YAML::Load("{a: {uniform: [2, 5]}, b: [0, {choice: [x, y, z]}]}");
  std::set<std::string> seen;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    rig::campaign::SampleGenerator g1(seed), g2(seed);
    const YAML::Node d1 = rig::campaign::draw_samples(spec, g1);
    const YAML::Node d2 = rig::campaign::draw_samples(spec, g2);
    const double a = d1["a"].as<double>();
    EXPECT_GE(a, 2.0);
    EXPECT_LE(a, 5.0);
    EXPECT_EQ(d1["a"].Scalar(), d2["a"].Scalar());
    EXPECT_EQ(d1["b"][0].as<int>(), 0);
    seen.insert(d1["b"][1].Scalar());
  }
  EXPECT_EQ(seen, (std::set<std::string>{"x", "y", "z"}));
  // The validation variants reach both ends and every choice.
  EXPECT_EQ(rig::campaign::sample_variant_count(spec), 3u);
  EXPECT_EQ(rig::campaign::sample_variant(spec, 0)["a"].as<double>(), 2.0);
  EXPECT_EQ(rig::campaign::sample_variant(spec, 1)["a"].as<double>(), 5.0);
  EXPECT_EQ(rig::campaign::sample_variant(spec, 2)["b"][1].Scalar(), "z");
}

TEST(Sampling, TheCampaignSeedChangesTheDrawsAndTheRuns) {
  const std::string text = R"(name: s
seed: SEED
entries:
  - name: e
    scenario: c1_landing
    seeds: [1]
    expect: survived
    samples: 4
    fault_sets:
      - name: loss
        faults:
          - {device: mav1/fc, kind: serial_byte_loss, at_s: 1, probability: {uniform: [0.0001, 0.01]}}
)";
  auto ids_for = [&](const std::string& seed) {
    std::string t = text;
    t.replace(t.find("SEED"), 4, seed);
    const auto c =
        CampaignFile::load(write_text(fresh_dir("seed") / "c.yaml", t), kSource / "models");
    std::vector<std::string> ids;
    for (const auto& r : rig::campaign::expand(c)) ids.push_back(r.id());
    return ids;
  };
  const auto a = ids_for("1");
  EXPECT_EQ(a.size(), 4u);
  EXPECT_EQ(std::set<std::string>(a.begin(), a.end()).size(), 4u) << "four different draws";
  EXPECT_EQ(ids_for("1"), a) << "the same file gives the same runs";
  const auto b = ids_for("2");
  for (const auto& id : b) EXPECT_EQ(std::count(a.begin(), a.end(), id), 0);
}

}  // namespace
