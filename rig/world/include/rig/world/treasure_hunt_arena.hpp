#pragma once
// The MBZIRC 2017 Challenge 3 (treasure hunt) arena: seeded layouts like the
// paper's simulation (13 static disks of the four colours and 3 yellow disks on
// slowly moving bases, randomly placed; orange objects; coloured ground
// markings that make colour perception harder; the start zone; the drop zone
// with its drop box) and the bodies that make a layout physical: the disks
// (rig/world/disks.hpp), the moving bases as kinematic boxes on circles that
// carry their disks by friction, the orange objects and the open drop box as
// static geoms, so a disk released over the box lands inside it.
//
//   const auto params = TreasureHuntArenaParams::load_named(models, "c3_treasure_hunt");
//   const TreasureHuntLayout layout = generate_layout(params, arena, layout_for_seed(params,
//   seed)); TreasureHuntArena hunt(world, params, layout);   // an actor: moves the bases
//
// A layout is a pure function of its layout seed (one of six in the file), drawn
// with a portable generator, so the same number gives the same arena on every
// machine. Parameters: models/arenas/c3_treasure_hunt.yaml; docs/treasure-hunt-rig.md.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/world/disks.hpp"
#include "rig/world/landing_vehicle.hpp"
#include "rig/world/world.hpp"

namespace rig::world {

//! A square area on the ground (start zone, drop zone).
struct SquareZone {
  Eigen::Vector2d centre_world_m = Eigen::Vector2d::Zero();  //!< [m]
  double size_m = 10.0;                                      //!< side [m]
  //! True when (x, y) lies inside the square grown by `margin_m` on every side.
  bool contains(const Eigen::Vector2d& p_world_m, double margin_m = 0.0) const;
};

struct DropBoxParams {
  double size_x_m = 1.0;           //!< outer size along its yaw [m]
  double size_y_m = 1.0;           //!< outer size across [m]
  double wall_height_m = 0.3;      //!< [m]
  double wall_thickness_m = 0.02;  //!< [m]
  double friction_mu = 0.5;        //!< its walls' friction
};

struct MovingBaseParams {
  double size_m = 0.6;           //!< side of the square platform [m]
  double height_m = 0.2;         //!< its top above the ground [m]
  double speed_m_s = 0.5;        //!< along its circle [m/s] (the rules: at most 5 km/h)
  double circle_radius_m = 4.0;  //!< [m]
  double friction_mu = 0.8;      //!< its top's friction (carries the disk)
};

struct TreasureHuntArenaParams {
  std::vector<std::uint64_t> layout_seeds;      //!< one per layout (six)
  std::array<int, 4> static_disks{4, 4, 3, 2};  //!< red, green, blue, yellow
  int moving_disks = 3;                         //!< yellow, on moving bases
  int orange_objects = 2;                       //!< large objects, not pickable by one MAV
  std::array<Eigen::Vector3d, 4> disk_rgb{};    //!< nominal colour per class (red..yellow)
  double field_margin_m = 3.0;                  //!< objects keep this from the arena's edge [m]
  double min_spacing_m = 4.0;                   //!< between any two objects [m]
  double zone_clearance_m = 3.0;                //!< objects keep this from the zones [m]
  SquareZone start_zone{};
  SquareZone drop_zone{};
  double box_zone_margin_m = 0.5;  //!< the box keeps this inside the drop zone [m]
  DropBoxParams box{};
  MovingBaseParams base{};
  Eigen::Vector3d orange_size_m{2.0, 0.2, 0.04};  //!< length, width, height [m]
  int markings = 12;                              //!< painted coloured patches
  Eigen::Vector2d marking_length_m{1.0, 4.0};     //!< range [m]
  Eigen::Vector2d marking_width_m{0.1, 0.4};      //!< range [m]
  std::vector<Eigen::Vector3d> marking_rgb;       //!< paint colours to draw from
  DiskBodyParams disk{};                          //!< what every disk is made of

  //! Reads the file root (maps layout, zones, drop_box, moving_base, orange_object,
  //! markings, disk, colours).
  static TreasureHuntArenaParams load(const firmware_bridge::params::ParameterNode& root);
  //! Loads `models/arenas/<name>.yaml` below `models_dir`.
  static TreasureHuntArenaParams load_named(const std::string& models_dir, const std::string& name);
};

//! A moving base's circle: p(t) = c + r (cos a, sin a), a = phase + direction * v / r * t.
struct MovingBasePath {
  Eigen::Vector2d centre_world_m = Eigen::Vector2d::Zero();  //!< [m]
  double radius_m = 4.0;                                     //!< [m]
  double speed_m_s = 0.5;                                    //!< [m/s]
  double phase_rad = 0.0;                                    //!< angle at t = 0 [rad]
  double direction = 1.0;                                    //!< +1 counter-clockwise, -1 not
  Eigen::Vector2d p_world_m(double t_s) const;               //!< footprint centre [m]
  Eigen::Vector2d v_world_m_s(double t_s) const;             //!< [m/s]
  double yaw_rad(double t_s) const;                          //!< heading along the circle
  double yaw_rate_rad_s() const { return direction * speed_m_s / radius_m; }
};

//! A painted rectangle on the ground.
struct GroundPaint {
  Eigen::Vector2d centre_world_m = Eigen::Vector2d::Zero();  //!< [m]
  double length_m = 1.0, width_m = 0.1, yaw_rad = 0.0;       //!< [m], [rad]
  Eigen::Vector3d rgb = Eigen::Vector3d::Ones();             //!< linear 0..1
};

struct OrangeObject {
  Eigen::Vector2d centre_world_m = Eigen::Vector2d::Zero();  //!< [m]
  double yaw_rad = 0.0;                                      //!< its length's direction [rad]
};

//! One arena: where everything is.
struct TreasureHuntLayout {
  int number = 1;          //!< 1..layouts
  std::uint64_t seed = 0;  //!< its layout seed
  //! Static disks first, then one per moving base (p_world_m on the base's top at t = 0).
  std::vector<DiskPlacement> disks;
  std::vector<MovingBasePath> bases;  //!< bases[k] carries disks[static_count + k]
  std::size_t static_count = 0;
  std::vector<OrangeObject> orange;
  std::vector<GroundPaint> paint;
  SquareZone start_zone{}, drop_zone{};
  Eigen::Vector2d box_centre_world_m = Eigen::Vector2d::Zero();  //!< [m]
  double box_yaw_rad = 0.0;                                      //!< [rad]
};

//! The layout number (1..count) a scenario seed selects: seeds 1..6 give layouts 1..6,
//! seed 7 layout 1 again (its other random sources differ).
int layout_for_seed(const TreasureHuntArenaParams& params, std::uint64_t scenario_seed);
//! Draws layout `number` (1..layout_seeds.size()) inside `arena`'s extents; throws
//! std::runtime_error when the objects do not fit the spacing rules.
TreasureHuntLayout generate_layout(const TreasureHuntArenaParams& params, const ArenaParams& arena,
                                   int number);

//! True when (x, y, z) lies inside the drop box's inner volume (within its walls, below
//! their top) of a box at `centre` with `yaw`.
bool inside_drop_box(const DropBoxParams& box, const Eigen::Vector2d& centre_world_m,
                     double yaw_rad, const Eigen::Vector3d& p_world_m);

class TreasureHuntArena final : public Actor {
 public:
  //! Adds the disks, the bases, the orange objects and the drop box to `world`.
  TreasureHuntArena(World& world, const TreasureHuntArenaParams& params,
                    const TreasureHuntLayout& layout);
  void before_step(World& world, double t_s, double h_s) override;
  void after_step(World&, double) override {}
  void append_truth(TruthFrame&) const override {}

  const TreasureHuntLayout& layout() const { return layout_; }
  const TreasureHuntArenaParams& params() const { return params_; }
  Disks& disks() { return *disks_; }
  const Disks& disks() const { return *disks_; }
  //! Base `k`'s true footprint centre and heading now.
  Eigen::Vector2d base_p_world_m(std::size_t k) const;
  double base_yaw_rad(std::size_t k) const;
  dBodyID base_body(std::size_t k) const { return bases_.at(k); }
  //! The base disk `i` started on (none for a static disk).
  std::optional<std::size_t> base_of_disk(std::size_t i) const;
  //! The geoms of the drop box's walls.
  const std::vector<GeomId>& box_geoms() const { return box_geoms_; }
  bool in_box(const Eigen::Vector3d& p_world_m) const {
    return inside_drop_box(params_.box, layout_.box_centre_world_m, layout_.box_yaw_rad, p_world_m);
  }

 private:
  void place_base(std::size_t k, double t_s, double h_s);

  TreasureHuntArenaParams params_;
  TreasureHuntLayout layout_;
  std::unique_ptr<Disks> disks_;
  std::vector<dBodyID> bases_;
  std::vector<GeomId> box_geoms_;
};

}  // namespace rig::world
