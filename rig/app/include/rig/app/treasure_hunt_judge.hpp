#pragma once
// Scoring MBZIRC 2017 Challenge 3, the treasure hunt, from the world's truth:
// each disk that has come to rest in the drop box earns its colour's points, one
// at rest in the drop zone but outside the box half of them (the rules); the
// time of each delivery, the disks picked (a gripper began to hold them), picks
// that failed (a descent with the magnet on that climbed away holding nothing),
// disks dropped outside the zone (released by the magnet going off) and lost
// (fallen off an energised magnet, outside the zone), airframe collisions,
// entries above the 20 m safety ceiling. The run ends `completed` when every
// disk is delivered, at `time_limit` (the scenario's, at most the trial's 20
// minutes), `crashed` or `aborted` (an autonomy that ended before).
// Parameters: models/judges/treasure_hunt.yaml; docs/treasure-hunt-rig.md.

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rig/app/judge.hpp"
#include "rig/world/treasure_hunt_arena.hpp"

namespace rig::app {

//! What the judge knows of the arena: the disks (order of DiskSample) and the targets.
struct TreasureHuntField {
  struct Disk {
    std::string name{};
    std::string colour{};  //!< red, green, blue, yellow
    bool moving = false;   //!< started on a moving base
  };
  std::vector<Disk> disks{};
  world::SquareZone drop_zone{};
  world::DropBoxParams box{};
  Eigen::Vector2d box_centre_world_m = Eigen::Vector2d::Zero();
  double box_yaw_rad = 0.0;
  int layout = 0;  //!< the layout number, for the report

  //! From a built arena.
  static TreasureHuntField of(const world::TreasureHuntArena& arena);
};

struct TreasureHuntJudgeParams {
  double crash_tilt_deg = 70.0;
  std::array<double, 4> points{1, 1, 2, 2};  //!< per colour in the box: red, green, blue, yellow
  double moving_points = 3.0;                //!< a disk from a moving base, in the box
  double zone_fraction = 0.5;                //!< in the zone but not in the box
  double trial_time_s = 1200.0;              //!< the rules' 20 minutes
  double ceiling_m = 20.0;                   //!< the safety ceiling above the ground
  double rest_speed_m_s = 0.05;              //!< a disk slower than this is at rest
  double rest_time_s = 0.5;                  //!< ... for this long
  double pick_attempt_height_m = 1.0;        //!< body below this with the magnet on: an attempt
  double pick_attempt_end_height_m = 2.0;    //!< ... that ends above this (or magnet off)
  //! Throws firmware_bridge::params::ParameterError naming file and line.
  static TreasureHuntJudgeParams load_file(const std::filesystem::path& file);
};

class TreasureHuntJudge final : public Judge {
 public:
  TreasureHuntJudge(TreasureHuntJudgeParams params, TreasureHuntField field, double time_limit_s);
  void observe(const RunSample& sample) override;
  std::optional<Verdict> verdict(const RunSample& sample, const ProcessStates& p) override;
  double max_tilt_deg() const override { return flights_.max_tilt_deg(); }
  nlohmann::json report() const override;

  //! Points of the disks delivered now.
  double points() const;
  //! Points with every disk in the box.
  double max_points() const;
  int delivered() const;
  int objects_picked() const;
  int picks() const { return picks_; }
  int failed_picks() const { return failed_picks_; }
  int dropped_outside() const { return dropped_outside_; }
  int lost() const { return lost_; }
  int collisions() const { return collisions_; }
  int ceiling_violations() const { return ceiling_violations_; }
  double time_limit_s() const { return time_limit_s_; }

 private:
  enum class Place : std::uint8_t { field, held, falling, box, zone, dropped, lost };
  struct DiskState {
    Place place = Place::field;
    bool ever_picked = false;
    bool released_by_magnet_off = false;                      //!< how its last release happened
    std::size_t holder = 0;                                   //!< the MAV that held it last
    double rest_since_s = -1;                                 //!< at rest since (none: moving)
    Eigen::Vector3d rest_anchor_m = Eigen::Vector3d::Zero();  //!< where it was then [m]
    std::optional<double> t_delivered_s{};
    Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  };
  struct Attempt {
    bool active = false;
    bool held = false;
  };
  double value_of(std::size_t i) const;
  static const char* name_of(Place p);
  void settle(std::size_t i, const DiskSample& d, double t_s);

  TreasureHuntJudgeParams params_;
  TreasureHuntField field_;
  double time_limit_s_;
  FlightLog flights_;
  std::vector<DiskState> disks_;
  std::vector<Attempt> attempts_;    // per MAV
  std::vector<bool> above_ceiling_;  // per MAV
  int picks_ = 0, failed_picks_ = 0, dropped_outside_ = 0, lost_ = 0;
  int collisions_ = 0, ceiling_violations_ = 0;
  double max_height_m_ = 0.0;
  std::optional<double> t_all_delivered_s_{};
  double t_s_ = 0.0;
};

}  // namespace rig::app
