#include "rig/campaign/run_spec.hpp"

#include <unistd.h>

#include <fstream>
#include <regex>
#include <set>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/campaign/sampling.hpp"
#include "rig/campaign/spec_hash.hpp"
#include "rig/faults/fault_schedule.hpp"
#include "rig/scenario/scenario.hpp"

namespace rig::campaign {
namespace {

namespace fs = std::filesystem;
using firmware_bridge::params::ParameterError;

// Sets a top-level scenario value, keeping its metadata (and so its range check) if it has any.
void set_value(YAML::Node& scenario, const std::string& key, const YAML::Node& value) {
  YAML::Node current = scenario[key];
  if (current.IsMap() && current["value"] && value.IsScalar()) {
    current["value"] = value;
  } else {
    scenario[key] = YAML::Clone(value);
  }
}

struct Composition {
  YAML::Node base;  //!< the base scenario as loaded
  const Entry* entry = nullptr;
  const FaultSet* fault_set = nullptr;  //!< may be null
  YAML::Node set_faults;                //!< the fault set's faults with draws made
  std::uint64_t seed = 0;
  std::string clock;
};

YAML::Node compose(const Composition& c) {
  YAML::Node s = YAML::Clone(c.base);
  s["seed"] = c.seed;
  if (!c.clock.empty()) s["clock"] = c.clock;
  if (c.entry->time_limit_s) set_value(s, "time_limit_s", YAML::Node(*c.entry->time_limit_s));
  if (c.entry->overrides.IsMap()) {
    for (const auto& o : c.entry->overrides) set_value(s, o.first.Scalar(), o.second);
  }
  if (c.fault_set != nullptr && c.set_faults.size() > 0) {
    YAML::Node faults(YAML::NodeType::Sequence);
    if (c.base["faults"] && c.base["faults"].IsSequence()) {
      for (const auto& f : c.base["faults"]) faults.push_back(YAML::Clone(f));
    }
    for (const auto& f : c.set_faults) faults.push_back(YAML::Clone(f));
    s["faults"] = faults;
  }
  return s;
}

std::string emit(const YAML::Node& node) {
  YAML::Emitter out;
  out << node;
  return std::string(out.c_str()) + "\n";
}

std::string clock_of(const YAML::Node& scenario) {
  return scenario["clock"] && scenario["clock"].IsScalar() ? scenario["clock"].Scalar()
                                                           : "lockstep";
}

// A problem in a composed scenario, told at the campaign line it comes from.
[[noreturn]] void fail_composed(const CampaignFile& campaign, const Composition& c,
                                const std::string& message) {
  // "TMP:LINE: key: expected ..." -> "key: expected ..."
  static const std::regex prefix(R"(^[^:]*:[0-9?]+: )");
  std::string what =
      std::regex_replace(message, prefix, "", std::regex_constants::format_first_only);
  const auto entry_index = static_cast<std::size_t>(c.entry - campaign.entries.data());
  std::string path = "entries[" + std::to_string(entry_index) + "]";
  std::string where = c.entry->where;
  std::smatch m;
  static const std::regex fault_index(R"(^faults\[([0-9]+)\])");
  const std::size_t own =
      c.base["faults"] && c.base["faults"].IsSequence() ? c.base["faults"].size() : 0;
  if (c.fault_set != nullptr && std::regex_search(what, m, fault_index)) {
    const std::size_t k = std::stoul(m[1].str());
    if (k >= own && k - own < c.fault_set->faults.size()) {
      where = campaign.file.string() + ":" +
              std::to_string(c.fault_set->faults[k - own].Mark().line + 1);
      const auto set_index = static_cast<std::size_t>(c.fault_set - c.entry->fault_sets.data());
      path +=
          ".fault_sets[" + std::to_string(set_index) + "].faults[" + std::to_string(k - own) + "]";
      what = m.suffix().str();
    }
  }
  if (!what.empty() && what.front() != '.' && what.front() != ':') path += ": ";
  throw ParameterError(where + ": " + path + what + " (in scenario " +
                       c.base["name"].as<std::string>("?") + ")");
}

// Loads a composed scenario the way `rig run` will, from a scratch file.
void check_composed(const CampaignFile& campaign, const Composition& c) {
  static const fs::path scratch =
      fs::temp_directory_path() / ("hilrig-campaign-check-" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(scratch);
    out << emit(compose(c));
  }
  try {
    const auto scenario = scenario::Scenario::load(scratch);
    faults::FaultSchedule::load(scenario);
  } catch (const ParameterError& e) {
    fs::remove(scratch);
    fail_composed(campaign, c, e.what());
  }
  fs::remove(scratch);
}

YAML::Node load_base(const fs::path& file) {
  return firmware_bridge::params::ParameterNode::load_file(file).yaml();
}

std::vector<std::string> kinds_of(const YAML::Node& base, const FaultSet* set) {
  std::vector<std::string> kinds;
  auto add = [&](const std::string& k) {
    if (std::find(kinds.begin(), kinds.end(), k) == kinds.end()) kinds.push_back(k);
  };
  if (base["faults"] && base["faults"].IsSequence()) {
    for (const auto& f : base["faults"])
      if (f["kind"] && f["kind"].IsScalar()) add(f["kind"].Scalar());
  }
  if (set != nullptr)
    for (const auto& k : set->kinds) add(k);
  return kinds;
}

void validate_entry(const CampaignFile& campaign, const Entry& e) {
  for (const auto& file : e.scenarios) {
    Composition c{load_base(file), &e, nullptr, {}, e.seeds.front(), e.clocks.front()};
    check_composed(campaign, c);
    for (const auto& set : e.fault_sets) {
      c.fault_set = &set;
      const std::size_t variants = set.sampled ? sample_variant_count(set.faults) : 1;
      for (std::size_t v = 0; v < variants; ++v) {
        c.set_faults = sample_variant(set.faults, v);
        check_composed(campaign, c);
      }
    }
  }
}

void expand_entry(const CampaignFile& campaign, const Entry& e, std::vector<RunSpec>& runs) {
  std::vector<const FaultSet*> sets;
  for (const auto& s : e.fault_sets) sets.push_back(&s);
  if (sets.empty()) sets.push_back(nullptr);
  for (const auto& file : e.scenarios) {
    const YAML::Node base = load_base(file);
    for (const FaultSet* set : sets) {
      const int samples = set != nullptr && set->sampled ? e.samples : 1;
      for (int sample = 0; sample < samples; ++sample) {
        YAML::Node drawn;
        if (set != nullptr) {
          SampleGenerator generator(seed_from_text(std::to_string(campaign.seed) + "/" + e.name +
                                                   "/" + set->name + "/" + std::to_string(sample)));
          drawn = draw_samples(set->faults, generator);
        }
        for (const auto seed : e.seeds) {
          for (const auto& clock : e.clocks) {
            const YAML::Node scenario = compose({base, &e, set, drawn, seed, clock});
            for (const double scale : e.camera_scales) {
              RunSpec r;
              r.scenario_yaml = emit(scenario);
              r.seed = seed;
              r.clock = clock_of(scenario);
              r.camera_scale = scale;
              r.entry = e.name;
              r.scenario = base["name"].as<std::string>("?");
              r.fault_set = set != nullptr ? set->name : "";
              r.sample = sample;
              r.fault_kinds = kinds_of(base, set);
              r.expect = e.expect;
              r.limits = e.limits;
              r.ceiling_m = campaign.ceiling_m;
              runs.push_back(std::move(r));
            }
          }
        }
      }
    }
  }
}

Expectation expectation_of(const std::string& text) {
  for (auto e : {Expectation::landed, Expectation::completed, Expectation::aborted})
    if (to_string(e) == text) return e;
  return Expectation::survived;
}

}  // namespace

nlohmann::json RunSpec::spec_json() const {
  return {{"format", 1},
          {"scenario_yaml", scenario_yaml},
          {"seed", seed},
          {"clock", clock},
          {"camera_scale", camera_scale}};
}

std::string RunSpec::spec_text() const {
  return spec_json().dump(2) + "\n";
}

std::string RunSpec::id() const {
  return sha256_hex(spec_text()).substr(0, 16);
}

nlohmann::json RunSpec::index_json() const {
  nlohmann::json limits_json = nlohmann::json::array();
  for (const auto& l : limits) {
    nlohmann::json j = {{"key", l.key}};
    if (l.min) j["min"] = *l.min;
    if (l.max) j["max"] = *l.max;
    limits_json.push_back(j);
  }
  return {{"id", id()},
          {"entry", entry},
          {"scenario", scenario},
          {"fault_set", fault_set},
          {"sample", sample},
          {"fault_kinds", fault_kinds},
          {"seed", seed},
          {"clock", clock},
          {"camera_scale", camera_scale},
          {"expect", to_string(expect)},
          {"limits", limits_json},
          {"ceiling_m", ceiling_m}};
}

RunSpec RunSpec::from_index_json(const nlohmann::json& j) {
  RunSpec r;
  r.entry = j.value("entry", "");
  r.scenario = j.value("scenario", "");
  r.fault_set = j.value("fault_set", "");
  r.sample = j.value("sample", 0);
  r.fault_kinds = j.value("fault_kinds", std::vector<std::string>{});
  r.seed = j.value("seed", std::uint64_t{0});
  r.clock = j.value("clock", "");
  r.camera_scale = j.value("camera_scale", 1.0);
  r.expect = expectation_of(j.value("expect", "survived"));
  r.ceiling_m = j.value("ceiling_m", 20.0);
  for (const auto& l : j.value("limits", nlohmann::json::array())) {
    Limit limit{l.value("key", ""), std::nullopt, std::nullopt};
    if (l.contains("min")) limit.min = l["min"].get<double>();
    if (l.contains("max")) limit.max = l["max"].get<double>();
    r.limits.push_back(limit);
  }
  return r;
}

std::vector<RunSpec> expand(const CampaignFile& campaign) {
  std::vector<RunSpec> all;
  for (const auto& e : campaign.entries) {
    validate_entry(campaign, e);
    expand_entry(campaign, e, all);
  }
  std::vector<RunSpec> runs;
  std::set<std::string> seen;
  for (auto& r : all)
    if (seen.insert(r.id()).second) runs.push_back(std::move(r));
  return runs;
}

}  // namespace rig::campaign
