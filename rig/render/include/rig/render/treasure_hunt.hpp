#pragma once
// How the objects of MBZIRC 2017 Challenge 3 (the treasure hunt) look to the cameras,
// as data (models/render/treasure_hunt_scene.yaml), and builders that put them into a
// Scene with that look. Looks only: where the objects are is chosen by whoever builds
// the scene (the rig from its world, tests, bench_render, render_frame).
//
//   const TreasureHuntLook look =
//   load_treasure_hunt_look("models/render/treasure_hunt_scene.yaml"); add_treasure_disk(scene,
//   look, DiskColour::red, {3.0, 1.5}); add_other_mav(scene, look, {2.0, -1.0, 6.0});   // the MAV
//   and its shadow ground.markings += start_zone_markings(look, {-40, -25}, 0.0);  (then rebuild
//   the map)

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "rig/render/appearance.hpp"
#include "rig/render/scene.hpp"

namespace rig::render {

//! The four disk colours of the rules.
enum class DiskColour : std::uint8_t { red = 0, green = 1, blue = 2, yellow = 3 };

struct TreasureHuntLook {
  double disk_diameter_m = 0.2;    //!< [m]
  double disk_thickness_m = 0.02;  //!< the disk's top above what it lies on [m]
  //! Albedo per DiskColour (red, green, blue, yellow).
  std::array<Colour, 4> disk_albedo{Colour{0.80f, 0.08f, 0.06f}, Colour{0.06f, 0.55f, 0.10f},
                                    Colour{0.05f, 0.12f, 0.70f}, Colour{0.90f, 0.78f, 0.05f}};
  double orange_length_m = 2.0;      //!< [m]
  double orange_width_m = 0.2;       //!< [m]
  double orange_thickness_m = 0.04;  //!< its top above the ground [m]
  Colour orange_albedo{0.95f, 0.45f, 0.05f};
  double drop_box_size_x_m = 1.0;       //!< outer size along the box's yaw [m]
  double drop_box_size_y_m = 1.0;       //!< outer size across [m]
  double drop_box_wall_height_m = 0.3;  //!< [m]
  Colour drop_box_wall_albedo{0.6f, 0.6f, 0.65f};
  Colour drop_box_floor_albedo{0.36f, 0.36f, 0.39f};
  double base_size_m = 0.6;    //!< side of a moving base's square platform [m]
  double base_height_m = 0.2;  //!< its top above the ground [m]
  Colour base_albedo{0.12f, 0.12f, 0.12f};
  double start_zone_size_m = 10.0;       //!< side of the start zone's square [m]
  double start_zone_line_width_m = 0.1;  //!< its painted outline [m]
  Colour start_zone_colour{0.95f, 0.95f, 0.95f};
  double mav_diameter_m = 0.65;  //!< another MAV (and a MAV's shadow) as a disk [m]
  Colour mav_albedo{0.1f, 0.1f, 0.1f};
  GripperLook gripper;  //!< the gripper's geometry follows models/devices/gripper.yaml

  const Colour& disk(DiskColour c) const { return disk_albedo[static_cast<std::size_t>(c)]; }
};

//! Loads models/render/treasure_hunt_scene.yaml; throws
//! firmware_bridge::params::ParameterError naming the file, the line and the key.
TreasureHuntLook load_treasure_hunt_look(const std::filesystem::path& path);

//! A disk lying on the ground, centred at (x, y).
void add_treasure_disk(Scene& scene, const TreasureHuntLook& look, DiskColour colour,
                       const Eigen::Vector2d& p_world_m);
//! A disk on a moving base whose footprint is centred at (x, y) (add_disk_on_base).
void add_treasure_disk_on_base(Scene& scene, const TreasureHuntLook& look, DiskColour colour,
                               const Eigen::Vector2d& p_world_m, double yaw_rad);
//! An orange object lying on the ground, centred at (x, y), its length along `yaw_rad`.
void add_orange_object(Scene& scene, const TreasureHuntLook& look, const Eigen::Vector2d& p_world_m,
                       double yaw_rad);
//! The drop box, centred at (x, y).
void add_treasure_drop_box(Scene& scene, const TreasureHuntLook& look,
                           const Eigen::Vector2d& p_world_m, double yaw_rad);
//! Another MAV at its position and its shadow.
void add_other_mav(Scene& scene, const TreasureHuntLook& look, const Eigen::Vector3d& p_world_m);
//! The disk `colour` held by the gripper of the MAV at `mav_pose`, with the magnet and the
//! rod (add_held_disk at kDefaultMagnetBody_m).
void add_treasure_held_disk(Scene& scene, const TreasureHuntLook& look, DiskColour colour,
                            const Pose& mav_pose);
//! The start zone's painted outline (a square of start_zone_size_m, outer edge) centred at
//! (x, y): append to GroundAppearance::markings and rebuild its marking_map.
std::vector<Marking> start_zone_markings(const TreasureHuntLook& look,
                                         const Eigen::Vector2d& centre_world_m, double yaw_rad);

}  // namespace rig::render
