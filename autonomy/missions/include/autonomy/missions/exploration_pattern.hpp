#pragma once
// The treasure hunt's exploration (paper Sec. 6.2): a rectangular spiral over the
// MAV's sector at the exploration height, from the sector's border inwards, lanes
// lane_spacing_m apart (less than the camera's footprint at that height, so that
// every object is seen whole at least once). After the first round the pattern
// starts at a random waypoint (seeded), so that an object that cannot be picked at
// the start does not waste time after every reset; after a pick the exploration
// goes on at the next waypoint.
#include <array>
#include <cstdint>
#include <random>
#include <vector>

namespace autonomy::missions {

struct SectorRect {
  std::array<double, 2> min_world_m{}, max_world_m{};  //!< field-frame corners [m]
};

//! The spiral's waypoints over `sector`, outermost loop first, `margin_m` inside its border.
std::vector<std::array<double, 2>> spiral_waypoints(const SectorRect& sector, double lane_spacing_m,
                                                    double margin_m);

class ExplorationPattern {
 public:
  ExplorationPattern(std::vector<std::array<double, 2>> waypoints, std::uint64_t seed)
      : waypoints_(std::move(waypoints)), rng_(seed) {}

  //! The waypoint to fly to now.
  const std::array<double, 2>& current() const { return waypoints_[index_]; }
  //! Reached: the next one; at the end of a round a new round starts at a random waypoint.
  void advance();
  int rounds_completed() const { return rounds_; }
  std::size_t index() const { return index_; }
  std::size_t size() const { return waypoints_.size(); }

 private:
  std::vector<std::array<double, 2>> waypoints_;
  std::mt19937_64 rng_;
  std::size_t index_ = 0;
  std::size_t start_ = 0;
  std::size_t flown_in_round_ = 0;
  int rounds_ = 0;
};

}  // namespace autonomy::missions
