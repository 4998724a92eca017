#include "rig/campaign/campaign_file.hpp"

#include <algorithm>
#include <set>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/campaign/sampling.hpp"
#include "rig/clock/clock_mode.hpp"
#include "rig/faults/fault_kind.hpp"

namespace rig::campaign {
namespace {

namespace fs = std::filesystem;
using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;

const std::vector<std::string> kTopKeys = {"name",  "description", "seed",   "ceiling_m",
                                           "slurm", "defaults",    "entries"};
// The keys of an entry; `defaults:` takes the same ones except name and description.
const std::vector<std::string> kEntryKeys = {
    "name",         "description", "scenario", "scenarios", "seeds",  "clock", "camera_scale",
    "time_limit_s", "fault_sets",  "samples",  "overrides", "expect", "limits"};
const std::vector<std::string> kSlurmKeys = {"cpus_per_task", "mem_mb",         "time_limit_min",
                                             "partition",     "array_throttle", "max_array_size",
                                             "extra_options"};
// Keys of a scenario an entry may not override: they have axes of their own or name things.
const std::vector<std::string> kFixedScenarioKeys = {"name",   "seed",     "clock",
                                                     "faults", "vehicles", "time_limit_s"};
const std::vector<std::string> kFaultKeys = {"device", "kind",       "at_s",
                                             "when",   "duration_s", "description"};

std::string joined(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) {
    if (!out.empty()) out += ", ";
    out += w;
  }
  return out;
}

[[noreturn]] void fail_here(const ParameterNode& node, const std::string& expected) {
  throw ParameterError(node.where() + ": " + (node.path().empty() ? "document" : node.path()) +
                       ": expected " + expected);
}

void check_keys(const ParameterNode& node, const std::vector<std::string>& allowed,
                const std::string& what) {
  if (!node.is_map()) fail_here(node, "a map (" + what + ")");
  for (const auto& key : node.keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      node.fail(key, "one of the keys of " + what + ": " + joined(allowed));
  }
}

std::string name_of(const ParameterNode& node, const std::string& key) {
  const std::string name = node.text(key);
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
  if (!ok) node.fail(key, "a name of lower-case letters, digits, '-' and '_'");
  return name;
}

// A scalar or a list of scalars, as a list of nodes.
std::vector<ParameterNode> one_or_many(const ParameterNode& parent, const std::string& key) {
  const ParameterNode node = parent.child(key);
  std::vector<ParameterNode> out;
  if (node.is_sequence()) {
    if (node.size() == 0) parent.fail(key, "a value or a non-empty list");
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(node.element(i));
  } else if (node.is_map()) {
    parent.fail(key, "a value or a list of values");
  } else {
    out.push_back(node);
  }
  return out;
}

// Sampling specs anywhere below `node`: ranges must be ordered, choices non-empty.
void check_sampling(const ParameterNode& node) {
  if (node.is_map() && (node.has("uniform") || node.has("choice"))) {
    check_keys(node, {"uniform", "choice"}, "a sampling spec");
    if (node.size() != 1) node.fail("choice", "either uniform or choice, not both");
    if (node.has("uniform")) {
      const auto range = node.numbers("uniform", 2);
      if (!(range[0] <= range[1])) node.fail("uniform", "a range [lo, hi] with lo <= hi");
    } else {
      const ParameterNode choices = node.child("choice");
      if (!choices.is_sequence() || choices.size() == 0)
        node.fail("choice", "a non-empty list of values");
    }
    return;
  }
  if (node.is_map()) {
    for (const auto& key : node.keys()) check_sampling(node.child(key));
  } else if (node.is_sequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) check_sampling(node.element(i));
  }
}

// Kind, device and parameter keys of one fault, as the fault schedule will take them.
void check_fault(const ParameterNode& fault) {
  if (!fault.is_map()) fail_here(fault, "a fault entry (a map with device and kind)");
  const std::string kind_name = fault.text("kind");
  const auto kind = faults::kind_from_string(kind_name);
  if (!kind) fault.fail("kind", "one of the fault kinds " + faults::valid_kinds_text());
  const auto& info = faults::info(*kind);
  const std::string device = fault.text("device");
  const auto slash = device.find('/');
  const std::string device_name = device.rfind("world/", 0) == 0 || slash == std::string::npos
                                      ? device
                                      : device.substr(slash + 1);
  if (std::find(info.devices.begin(), info.devices.end(), device_name) == info.devices.end()) {
    std::vector<std::string> names;
    for (const auto d : info.devices)
      names.emplace_back(d.find('/') == std::string_view::npos ? "<vehicle>/" + std::string(d)
                                                               : std::string(d));
    fault.fail("device", "a device " + kind_name + " acts on: " + joined(names));
  }
  std::vector<std::string> allowed = kFaultKeys;
  for (const auto p : info.parameters) allowed.emplace_back(p);
  check_keys(fault, allowed, "a " + kind_name + " fault");
  check_sampling(fault);
}

std::vector<FaultSet> load_fault_sets(const ParameterNode& parent) {
  const ParameterNode list = parent.child("fault_sets");
  if (!list.is_sequence() || list.size() == 0)
    parent.fail("fault_sets", "a non-empty list of {name, faults}");
  std::vector<FaultSet> sets;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ParameterNode node = list.element(i);
    check_keys(node, {"name", "description", "faults"}, "a fault set");
    FaultSet set;
    set.name = name_of(node, "name");
    for (const auto& other : sets)
      if (other.name == set.name)
        node.fail("name", "a fault set name not used before in the entry");
    const ParameterNode faults = node.child("faults");
    if (!faults.is_sequence()) node.fail("faults", "a list of fault entries (may be empty)");
    for (std::size_t k = 0; k < faults.size(); ++k) {
      const ParameterNode fault = faults.element(k);
      check_fault(fault);
      const std::string kind = fault.text("kind");
      if (std::find(set.kinds.begin(), set.kinds.end(), kind) == set.kinds.end())
        set.kinds.push_back(kind);
    }
    set.faults = faults.yaml();
    set.where = node.where();
    set.sampled = has_sampling_spec(set.faults);
    sets.push_back(std::move(set));
  }
  return sets;
}

std::vector<std::uint64_t> load_seeds(const ParameterNode& parent) {
  const ParameterNode node = parent.child("seeds");
  std::vector<std::uint64_t> seeds;
  if (node.is_map()) {
    check_keys(node, {"from", "to"}, "a seed range");
    const auto from = node.integer("from", 0, INT64_MAX);
    const auto to = node.integer("to", 0, INT64_MAX);
    if (to < from || to - from >= 100000) node.fail("to", "an end >= from, at most 100000 seeds");
    for (auto s = from; s <= to; ++s) seeds.push_back(static_cast<std::uint64_t>(s));
    return seeds;
  }
  for (const auto& s : one_or_many(parent, "seeds")) {
    const double v = s.as_number();
    if (v < 0 || v != static_cast<double>(static_cast<std::uint64_t>(v)))
      fail_here(s, "a seed (an integer >= 0)");
    seeds.push_back(static_cast<std::uint64_t>(v));
  }
  return seeds;
}

std::vector<Limit> load_limits(const ParameterNode& parent) {
  const ParameterNode node = parent.child("limits");
  check_keys(node, limit_keys(), "limits (figures of result.json)");
  std::vector<Limit> limits;
  for (const auto& key : node.keys()) {
    const ParameterNode bound = node.child(key);
    check_keys(bound, {"min", "max"}, "a limit");
    Limit l{key, std::nullopt, std::nullopt};
    if (bound.has("min")) l.min = bound.number("min");
    if (bound.has("max")) l.max = bound.number("max");
    if (!l.min && !l.max) node.fail(key, "a limit with min, max or both");
    if (l.min && l.max && *l.min > *l.max) bound.fail("max", "a max >= min");
    limits.push_back(l);
  }
  return limits;
}

fs::path resolve_scenario(const ParameterNode& node, const fs::path& campaign_dir,
                          const fs::path& models_dir) {
  const std::string text = node.yaml().IsScalar() ? node.yaml().Scalar() : "";
  const fs::path file = text.size() > 5 && text.ends_with(".yaml")
                            ? campaign_dir / text
                            : models_dir / "scenarios" / (text + ".yaml");
  if (text.empty() || !fs::is_regular_file(file)) {
    throw ParameterError(node.where() + ": " + node.path() +
                         ": expected a scenario name in models/scenarios or a .yaml path, got '" +
                         text + "' (" + file.string() + " does not exist)");
  }
  return file;
}

// An entry's key from the entry, else from `defaults:`.
struct EntryView {
  ParameterNode entry;
  std::optional<ParameterNode> defaults;
  std::optional<ParameterNode> owner(const std::string& key) const {
    if (entry.has(key)) return entry;
    if (defaults && defaults->has(key)) return defaults;
    return std::nullopt;
  }
};

void load_axes(const EntryView& v, Entry& e) {
  if (const auto o = v.owner("seeds"))
    e.seeds = load_seeds(*o);
  else
    v.entry.fail("seeds", "a list of seeds or {from: A, to: B} (here or in defaults)");
  e.clocks = {""};
  if (const auto o = v.owner("clock")) {
    e.clocks.clear();
    for (const auto& c : one_or_many(*o, "clock")) {
      const std::string text = c.yaml().IsScalar() ? c.yaml().Scalar() : "";
      try {
        e.clocks.push_back(clock::ClockMode::parse(text).to_string());
      } catch (const std::exception&) {
        throw ParameterError(c.where() + ": " + c.path() +
                             ": expected lockstep, realtime or scaled:N, got '" + text + "'");
      }
    }
  }
  e.camera_scales = {1.0};
  if (const auto o = v.owner("camera_scale")) {
    e.camera_scales.clear();
    for (const auto& c : one_or_many(*o, "camera_scale")) {
      const double s = c.as_number();
      if (s < 0.05 || s > 1.0) fail_here(c, "a camera scale in [0.05, 1]");
      e.camera_scales.push_back(s);
    }
  }
}

void load_scenario_keys(const EntryView& v, Entry& e, const fs::path& campaign_dir,
                        const fs::path& models_dir) {
  if (v.entry.has("scenario") && v.entry.has("scenarios"))
    v.entry.fail("scenarios", "either scenario or scenarios, not both");
  const bool entry_has = v.entry.has("scenario") || v.entry.has("scenarios");
  const auto pick = [&](const char* key) -> std::optional<ParameterNode> {
    if (v.entry.has(key)) return v.entry;
    if (!entry_has && v.defaults && v.defaults->has(key)) return v.defaults;
    return std::nullopt;
  };
  const auto one = pick("scenario");
  const auto many = pick("scenarios");
  if (one) {
    e.scenarios.push_back(resolve_scenario(one->child("scenario"), campaign_dir, models_dir));
  } else if (many) {
    for (const auto& s : one_or_many(*many, "scenarios"))
      e.scenarios.push_back(resolve_scenario(s, campaign_dir, models_dir));
  } else {
    v.entry.fail("scenario", "a scenario (here or in defaults)");
  }
  if (const auto o = v.owner("time_limit_s"))
    e.time_limit_s = o->number("time_limit_s", 0.1, 86400);
  if (const auto o = v.owner("overrides")) {
    const ParameterNode node = o->child("overrides");
    if (!node.is_map()) o->fail("overrides", "a map of top-level scenario keys");
    for (const auto& key : node.keys()) {
      if (std::find(kFixedScenarioKeys.begin(), kFixedScenarioKeys.end(), key) !=
          kFixedScenarioKeys.end())
        node.fail(key, "a scenario key other than " + joined(kFixedScenarioKeys) +
                           " (those are the entry's own keys)");
    }
    e.overrides = node.yaml();
  }
}

Entry load_entry(const EntryView& v, const fs::path& campaign_dir, const fs::path& models_dir) {
  check_keys(v.entry, kEntryKeys, "a campaign entry");
  Entry e;
  e.name = name_of(v.entry, "name");
  e.where = v.entry.where();
  if (v.entry.has("description")) e.description = v.entry.text("description");
  load_scenario_keys(v, e, campaign_dir, models_dir);
  load_axes(v, e);
  if (const auto o = v.owner("fault_sets")) e.fault_sets = load_fault_sets(*o);
  if (const auto o = v.owner("samples"))
    e.samples = static_cast<int>(o->integer("samples", 1, 10000));
  const auto expect = v.owner("expect");
  if (!expect)
    v.entry.fail("expect", "landed, completed, aborted or survived (here or in defaults)");
  const std::string ex = expect->choice("expect", {"landed", "completed", "aborted", "survived"});
  e.expect = ex == "landed"      ? Expectation::landed
             : ex == "completed" ? Expectation::completed
             : ex == "aborted"   ? Expectation::aborted
                                 : Expectation::survived;
  if (const auto o = v.owner("limits")) e.limits = load_limits(*o);
  return e;
}

SlurmResources load_slurm(const ParameterNode& node) {
  check_keys(node, kSlurmKeys, "slurm resources");
  SlurmResources r;
  auto integer = [&](const char* key, int lo, int hi, int& out) {
    if (node.has(key)) out = static_cast<int>(node.integer(key, lo, hi));
  };
  integer("cpus_per_task", 1, 1024, r.cpus_per_task);
  integer("mem_mb", 16, 16 * 1024 * 1024, r.mem_mb);
  integer("time_limit_min", 1, 100000, r.time_limit_min);
  integer("array_throttle", 0, 100000, r.array_throttle);
  integer("max_array_size", 1, 4000000, r.max_array_size);
  if (node.has("partition")) r.partition = name_of(node, "partition");
  if (node.has("extra_options")) {
    for (const auto& o : one_or_many(node, "extra_options")) {
      const std::string text = o.yaml().IsScalar() ? o.yaml().Scalar() : "";
      if (text.rfind("--", 0) != 0 || text.find('\n') != std::string::npos)
        throw ParameterError(o.where() + ": " + o.path() +
                             ": expected an sbatch option such as "
                             "--account=NAME, got '" +
                             text + "'");
      r.extra_options.push_back(text);
    }
  }
  return r;
}

}  // namespace

std::string to_string(Expectation e) {
  switch (e) {
    case Expectation::landed:
      return "landed";
    case Expectation::completed:
      return "completed";
    case Expectation::aborted:
      return "aborted";
    case Expectation::survived:
      return "survived";
  }
  return "?";
}

const std::vector<std::string>& limit_keys() {
  static const std::vector<std::string> keys = {
      "t_landed_s",         "t_touchdown_s", "t_first_detection_s",
      "touchdown_offset_m", "max_tilt_deg",  "missed_deadlines",
      "sim_time_s",         "wall_time_s",   "max_height_m"};
  return keys;
}

CampaignFile CampaignFile::load(const fs::path& file, const fs::path& models_dir) {
  const ParameterNode root = ParameterNode::load_file(file);
  check_keys(root, kTopKeys, "a campaign file");
  CampaignFile c;
  c.file = file;
  c.name = name_of(root, "name");
  if (root.has("description")) c.description = root.text("description");
  if (root.has("seed")) c.seed = static_cast<std::uint64_t>(root.integer("seed", 0, INT64_MAX));
  if (root.has("ceiling_m")) c.ceiling_m = root.number("ceiling_m", 0.5, 10000);
  if (root.has("slurm")) c.slurm = load_slurm(root.child("slurm"));
  std::optional<ParameterNode> defaults;
  if (root.has("defaults")) {
    defaults = root.child("defaults");
    std::vector<std::string> keys(kEntryKeys.begin() + 2, kEntryKeys.end());
    check_keys(*defaults, keys, "the defaults of every entry");
  }
  const ParameterNode entries = root.child("entries");
  if (!entries.is_sequence() || entries.size() == 0)
    root.fail("entries", "a non-empty list of campaign entries");
  for (std::size_t i = 0; i < entries.size(); ++i) {
    Entry e = load_entry({entries.element(i), defaults}, file.parent_path(), models_dir);
    for (const auto& other : c.entries)
      if (other.name == e.name) entries.element(i).fail("name", "an entry name not used before");
    c.entries.push_back(std::move(e));
  }
  return c;
}

}  // namespace rig::campaign
