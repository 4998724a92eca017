#include "autonomy/app/navigation_history.hpp"

#include <algorithm>

namespace autonomy::app {

void NavigationHistory::add(const NavigationSample& sample) {
  if (!samples_.empty() && sample.t_s <= samples_.back().t_s) return;
  samples_.push_back(sample);
  while (samples_.size() > 2 && samples_.front().t_s < sample.t_s - history_s_)
    samples_.pop_front();
}

std::optional<NavigationSample> NavigationHistory::at(double t_s) const {
  if (samples_.empty()) return std::nullopt;
  if (t_s <= samples_.front().t_s) {
    if (samples_.front().t_s - t_s > nearest_sample_s_) return std::nullopt;
    return samples_.front();
  }
  if (t_s >= samples_.back().t_s) {
    if (t_s - samples_.back().t_s > nearest_sample_s_) return std::nullopt;
    return samples_.back();
  }
  const auto after = std::find_if(samples_.begin(), samples_.end(),
                                  [&](const NavigationSample& s) { return s.t_s >= t_s; });
  const NavigationSample& b = *after;
  const NavigationSample& a = *std::prev(after);
  const double w = (t_s - a.t_s) / (b.t_s - a.t_s);
  NavigationSample s;
  s.t_s = t_s;
  s.p_world_m = (1 - w) * a.p_world_m + w * b.p_world_m;
  s.q_ned_frd = a.q_ned_frd.slerp(w, b.q_ned_frd);
  return s;
}

}  // namespace autonomy::app
