#pragma once
// The treasure hunt's exploration (paper Sec. 6.2): a rectangular spiral over the
// MAV's sector at the exploration height, from the sector's border inwards, lanes
// lane_spacing_m apart (less than the camera's footprint at that height, so that
// every object is seen whole at least once). After the first round the pattern
// starts at a random waypoint (seeded), so that an object that cannot be picked at
// the start does not waste time after every reset. After a pick the exploration
// goes on where it was left, then to the waypoint it was flying to: flown straight
// to that waypoint from the drop zone, the rest of the lane went unseen for a round
// (issue 18's arenas: 40-44 % of a hunt was exploring).
#include <array>
#include <cstdint>
#include <optional>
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

  //! The point to fly to now: where the exploration was left, else the waypoint.
  const std::array<double, 2>& current() const {
    return resume_world_m_ ? *resume_world_m_ : waypoints_[index_];
  }
  //! Reached: the waypoint after a resume point, else the next one; at the end of a
  //! round a new round starts at a random waypoint.
  void advance();
  //! The exploration is left at `p_world_m` (an object to pick): it resumes there. Left
  //! again before getting back there, it still resumes at the first such point.
  void leave_at(const std::array<double, 2>& p_world_m) {
    if (!resume_world_m_) resume_world_m_ = p_world_m;
  }
  int rounds_completed() const { return rounds_; }
  std::size_t index() const { return index_; }
  std::size_t size() const { return waypoints_.size(); }

 private:
  std::vector<std::array<double, 2>> waypoints_;
  std::mt19937_64 rng_;
  std::optional<std::array<double, 2>> resume_world_m_;
  std::size_t index_ = 0;
  std::size_t start_ = 0;
  std::size_t flown_in_round_ = 0;
  int rounds_ = 0;
};

}  // namespace autonomy::missions
