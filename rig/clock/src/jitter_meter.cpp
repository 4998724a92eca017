#include "rig/clock/jitter_meter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rig::clock {

double percentile(std::vector<std::int64_t> values, double p) {
  if (values.empty()) return 0.0;
  const auto n = static_cast<double>(values.size());
  auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * n));
  rank = std::clamp<std::size_t>(rank, 1, values.size());
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank - 1),
                   values.end());
  return static_cast<double>(values[rank - 1]);
}

int JitterMeter::add_device(const std::string& name, std::int64_t nominal_period_ns) {
  if (nominal_period_ns <= 0)
    throw std::invalid_argument("jitter meter: period of " + name + " must be > 0");
  devices_.push_back({name, nominal_period_ns, 0, 0, 0, {}});
  return static_cast<int>(devices_.size() - 1);
}

void JitterMeter::record(int device, std::int64_t wall_ns) {
  Device& d = devices_.at(static_cast<std::size_t>(device));
  if (d.outputs == 0) {
    d.first_ns = wall_ns;
  } else {
    d.jitter_ns.push_back(std::abs(wall_ns - d.last_ns - d.nominal_ns));
  }
  d.last_ns = wall_ns;
  ++d.outputs;
}

JitterStats JitterMeter::report(int device) const {
  const Device& d = devices_.at(static_cast<std::size_t>(device));
  JitterStats s{d.name, d.nominal_ns};
  s.outputs = d.outputs;
  if (d.outputs > 1) {
    s.mean_period_ns =
        static_cast<double>(d.last_ns - d.first_ns) / static_cast<double>(d.outputs - 1);
  }
  s.p50_ns = percentile(d.jitter_ns, 50.0);
  s.p99_ns = percentile(d.jitter_ns, 99.0);
  s.max_ns = d.jitter_ns.empty()
                 ? 0.0
                 : static_cast<double>(*std::max_element(d.jitter_ns.begin(), d.jitter_ns.end()));
  return s;
}

std::vector<JitterStats> JitterMeter::report() const {
  std::vector<JitterStats> out;
  for (std::size_t i = 0; i < devices_.size(); ++i) out.push_back(report(static_cast<int>(i)));
  return out;
}

}  // namespace rig::clock
