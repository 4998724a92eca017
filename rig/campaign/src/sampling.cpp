#include "rig/campaign/sampling.hpp"

#include <algorithm>
#include <cstdio>

namespace rig::campaign {
namespace {

std::string six_digits(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// Replaces each spec found by `pick`, walking maps and lists in document order.
template <typename Pick>
YAML::Node replace_specs(const YAML::Node& node, Pick& pick) {
  if (is_sampling_spec(node)) return pick(node);
  if (node.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    for (const auto& e : node) out[e.first.Scalar()] = replace_specs(e.second, pick);
    return out;
  }
  if (node.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const auto& e : node) out.push_back(replace_specs(e, pick));
    return out;
  }
  return YAML::Clone(node);
}

}  // namespace

std::uint64_t SampleGenerator::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SampleGenerator::unit() {
  return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

bool is_sampling_spec(const YAML::Node& node) {
  return node.IsMap() && node.size() == 1 && (node["uniform"] || node["choice"]);
}

bool has_sampling_spec(const YAML::Node& node) {
  if (is_sampling_spec(node)) return true;
  if (node.IsMap()) {
    for (const auto& e : node)
      if (has_sampling_spec(e.second)) return true;
  } else if (node.IsSequence()) {
    for (const auto& e : node)
      if (has_sampling_spec(e)) return true;
  }
  return false;
}

YAML::Node draw_samples(const YAML::Node& node, SampleGenerator& generator) {
  auto pick = [&](const YAML::Node& spec) -> YAML::Node {
    if (spec["uniform"]) {
      const double lo = spec["uniform"][0].as<double>();
      const double hi = spec["uniform"][1].as<double>();
      return YAML::Node(six_digits(lo + (hi - lo) * generator.unit()));
    }
    const YAML::Node& choices = spec["choice"];
    const auto i = static_cast<std::size_t>(generator.next() % choices.size());
    return YAML::Clone(choices[i]);
  };
  return replace_specs(node, pick);
}

YAML::Node sample_variant(const YAML::Node& node, std::size_t variant) {
  auto pick = [&](const YAML::Node& spec) -> YAML::Node {
    if (spec["uniform"]) return YAML::Clone(spec["uniform"][variant % 2]);
    const YAML::Node& choices = spec["choice"];
    return YAML::Clone(choices[variant % choices.size()]);
  };
  return replace_specs(node, pick);
}

std::size_t sample_variant_count(const YAML::Node& node) {
  if (is_sampling_spec(node))
    return node["choice"] ? std::max<std::size_t>(2, node["choice"].size()) : 2;
  std::size_t n = 2;
  if (node.IsMap()) {
    for (const auto& e : node) n = std::max(n, sample_variant_count(e.second));
  } else if (node.IsSequence()) {
    for (const auto& e : node) n = std::max(n, sample_variant_count(e));
  }
  return n;
}

}  // namespace rig::campaign
