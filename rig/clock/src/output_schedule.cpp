#include "rig/clock/output_schedule.hpp"

#include <algorithm>
#include <stdexcept>

namespace rig::clock {

int OutputSchedule::add_device(const std::string& name, std::int64_t period_ns,
                               std::int64_t phase_ns, int rank) {
  if (period_ns <= 0)
    throw std::invalid_argument("output schedule: period of " + name + " must be > 0");
  if (phase_ns < 0)
    throw std::invalid_argument("output schedule: phase of " + name + " must be >= 0");
  devices_.push_back({name, period_ns, phase_ns, rank});
  return static_cast<int>(devices_.size() - 1);
}

void OutputSchedule::due(std::int64_t from_ns, std::int64_t to_ns,
                         std::vector<DueOutput>& out) const {
  const std::size_t first = out.size();
  for (std::size_t i = 0; i < devices_.size(); ++i) {
    const Device& d = devices_[i];
    // First stamp phase + k*period strictly after from_ns.
    std::int64_t k = 0;
    if (from_ns >= d.phase_ns) k = (from_ns - d.phase_ns) / d.period_ns + 1;
    for (std::int64_t t = d.phase_ns + k * d.period_ns; t <= to_ns; t += d.period_ns) {
      out.push_back({static_cast<int>(i), t});
    }
  }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
            [this](const DueOutput& a, const DueOutput& b) {
              if (a.stamp_ns != b.stamp_ns) return a.stamp_ns < b.stamp_ns;
              const int ra = devices_[static_cast<std::size_t>(a.device)].rank;
              const int rb = devices_[static_cast<std::size_t>(b.device)].rank;
              if (ra != rb) return ra < rb;
              return a.device < b.device;
            });
}

}  // namespace rig::clock
