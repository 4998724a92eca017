#include "autonomy/missions/exploration_pattern.hpp"

#include <algorithm>
#include <stdexcept>

namespace autonomy::missions {

std::vector<std::array<double, 2>> spiral_waypoints(const SectorRect& sector, double lane_spacing_m,
                                                    double margin_m) {
  if (!(lane_spacing_m > 0)) throw std::invalid_argument("spiral: lane spacing must be positive");
  double x0 = sector.min_world_m[0] + margin_m, y0 = sector.min_world_m[1] + margin_m;
  double x1 = sector.max_world_m[0] - margin_m, y1 = sector.max_world_m[1] - margin_m;
  std::vector<std::array<double, 2>> w;
  if (x1 < x0 || y1 < y0) {
    w.push_back({(sector.min_world_m[0] + sector.max_world_m[0]) / 2,
                 (sector.min_world_m[1] + sector.max_world_m[1]) / 2});
    return w;
  }
  // Loops clockwise from the south-west corner; each loop's last leg stops one lane
  // short of its start, where the next loop, one lane further in, begins. What is left
  // thinner than a lane is flown along its middle.
  while (true) {
    if (x1 - x0 < lane_spacing_m || y1 - y0 < lane_spacing_m) {
      if (x1 - x0 >= y1 - y0) {
        w.push_back({x0, (y0 + y1) / 2});
        w.push_back({x1, (y0 + y1) / 2});
      } else {
        w.push_back({(x0 + x1) / 2, y0});
        w.push_back({(x0 + x1) / 2, y1});
      }
      break;
    }
    w.push_back({x0, y0});
    w.push_back({x0, y1});
    w.push_back({x1, y1});
    w.push_back({x1, y0});
    w.push_back({x0 + lane_spacing_m, y0});
    x0 += lane_spacing_m, y0 += lane_spacing_m, x1 -= lane_spacing_m, y1 -= lane_spacing_m;
  }
  return w;
}

void ExplorationPattern::advance() {
  if (resume_world_m_) {
    resume_world_m_.reset();
    return;
  }
  ++flown_in_round_;
  index_ = (index_ + 1) % waypoints_.size();
  if (flown_in_round_ >= waypoints_.size()) {
    ++rounds_;
    flown_in_round_ = 0;
    std::uniform_int_distribution<std::size_t> pick(0, waypoints_.size() - 1);
    start_ = pick(rng_);
    index_ = start_;
  }
}

}  // namespace autonomy::missions
