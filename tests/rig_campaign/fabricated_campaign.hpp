#pragma once
// A campaign folder of `n` done runs whose result.json and run.json are made
// up here (no rig runs), with the tallies the report must arrive at, counted
// independently of the report's code.

#include <map>
#include <string>

#include "campaign_test_support.hpp"
#include "rig/campaign/campaign_dir.hpp"

namespace campaign_test {

struct Tally {
  int runs = 0;
  int passed = 0;
};

struct FabricatedCampaign {
  fs::path dir;
  std::map<std::string, Tally> per_scenario;
  std::map<std::string, Tally> per_kind;
  int failed = 0;
};

inline FabricatedCampaign fabricate_campaign(const fs::path& base, int n) {
  FabricatedCampaign f{base / "campaign", {}, {}, 0};
  rig::campaign::CampaignFile campaign;
  campaign.name = "fabricated";
  campaign.file = write_text(base / "fabricated.yaml", "name: fabricated\n");
  std::vector<rig::campaign::RunSpec> specs;
  const char* kinds[] = {"wind_gust", "gnss_jump", "serial_latency"};
  for (int i = 0; i < n; ++i) {
    rig::campaign::RunSpec r;
    r.scenario = i % 3 == 0 ? "c1_landing_wind" : "c1_landing";
    r.scenario_yaml = "name: " + r.scenario + "\n";
    r.seed = static_cast<std::uint64_t>(i);
    r.clock = "lockstep";
    r.camera_scale = 0.5;
    r.entry = "e" + std::to_string(i % 2);
    r.fault_set = "set";
    if (i % 4 != 0) r.fault_kinds = {kinds[i % 3]};
    r.expect = rig::campaign::Expectation::landed;
    r.limits = {{"touchdown_offset_m", std::nullopt, 0.35}};
    specs.push_back(r);
  }
  const rig::campaign::CampaignDir dir(f.dir);
  dir.write(campaign, specs);
  for (int i = 0; i < n; ++i) {
    // Every 5th run times out, every 7th lands too far off: failed; the others pass.
    const bool timeout = i % 5 == 0;
    const double offset = i % 7 == 0 ? 0.5 : 0.01 * (i % 30);
    const bool passed = !timeout && offset <= 0.35;
    const fs::path run = dir.run_dir(specs[static_cast<std::size_t>(i)].id());
    nlohmann::json result = {
        {"outcome", timeout ? "timeout" : "landed"},
        {"seed", i},
        {"t_touchdown_s", timeout ? nlohmann::json(nullptr) : nlohmann::json(30.0 + i % 9)},
        {"touchdown_offset_m", timeout ? nlohmann::json(nullptr) : nlohmann::json(offset)}};
    write_text(run / "result.json", result.dump());
    write_text(run / "run.json", nlohmann::json({{"exit_code", timeout ? 1 : 0},
                                                 {"exit", "exited"},
                                                 {"result", true},
                                                 {"wall_s", 50.0},
                                                 {"max_height_m", 8.0}})
                                     .dump());
    write_text(run / "attempts.log", "start x\nend x\n");
    auto count = [&](Tally& t) {
      ++t.runs;
      t.passed += passed ? 1 : 0;
    };
    count(f.per_scenario[specs[static_cast<std::size_t>(i)].scenario]);
    count(f.per_kind[i % 4 != 0 ? kinds[i % 3] : "none"]);
    f.failed += passed ? 0 : 1;
  }
  return f;
}

}  // namespace campaign_test
