#pragma once
// Small statistics helpers for the noise-model tests.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numeric>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::sensors::test {

inline double mean(const std::vector<double>& x) {
  return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

inline double variance(const std::vector<double>& x) {
  const double m = mean(x);
  double s = 0.0;
  for (const double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

//! Sample autocorrelation at `lag` samples.
inline double autocorrelation(const std::vector<double>& x, std::size_t lag) {
  const double m = mean(x);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    den += (x[i] - m) * (x[i] - m);
    if (i + lag < x.size()) num += (x[i] - m) * (x[i + lag] - m);
  }
  return num / den;
}

//! A file of models/, found through the environment ctest sets.
inline firmware_bridge::params::ParameterNode load_model(const std::string& relative) {
  const char* root = std::getenv("HILRIG_SOURCE_DIR");
  const std::filesystem::path base = root ? root : HILRIG_TEST_SOURCE_DIR;
  return firmware_bridge::params::ParameterNode::load_file(base / "models" / relative);
}

}  // namespace rig::sensors::test
