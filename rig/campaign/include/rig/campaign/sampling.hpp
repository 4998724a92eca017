#pragma once
// Seeded sampling of fault parameters from ranges. In a fault set any value
// may be a sampling spec instead of a number or a word:
//
//   rate_m_s: {uniform: [0.01, 0.05]}     a number drawn uniformly in [lo, hi]
//   direction: {choice: [to_driver, both]} one of the values, each equally likely
//
// A draw depends only on its seed (from the campaign's seed, the entry, the
// fault set and the sample index) and on the spec's place in the document, so
// the same campaign file gives the same runs on every machine. Drawn numbers
// are rounded to 6 significant digits so the scenarios read well and hash the same.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>

namespace rig::campaign {

//! SplitMix64: a small, portable generator (std:: distributions differ between libraries).
class SampleGenerator {
 public:
  explicit SampleGenerator(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  //! Uniform in [0, 1).
  double unit();

 private:
  std::uint64_t state_;
};

//! True for a map {uniform: [lo, hi]} or {choice: [...]}.
bool is_sampling_spec(const YAML::Node& node);
//! True if `node` holds a sampling spec anywhere.
bool has_sampling_spec(const YAML::Node& node);
//! A deep copy of `node` with every sampling spec replaced by a draw, in document order.
YAML::Node draw_samples(const YAML::Node& node, SampleGenerator& generator);
//! A deep copy with each spec replaced by one of its extremes for validation: uniform gives
//! lo for even `variant`, hi for odd; choice gives element `variant` modulo its size.
YAML::Node sample_variant(const YAML::Node& node, std::size_t variant);
//! How many variants sample_variant needs so every extreme and choice is seen (at least 2).
std::size_t sample_variant_count(const YAML::Node& node);

}  // namespace rig::campaign
