#pragma once
// A frame's scene as plain data, in the field frame (z up): the ground plane
// is implicit; everything above it is a small set of flat primitives, which is
// all the arena needs and keeps ray casting exact and cheap:
//
//   HorizontalPatch  a rectangle or disk in the plane z = height (platform top,
//                    disks, the orange objects, the drop box floor, a MAV seen from below)
//   VerticalWall     a vertical rectangle between two ground points and two heights
//                    (vehicle sides, drop box walls)
//
// The builders below turn arena objects into primitives; an adapter in the rig
// fills a Scene from the world state every frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "rig/render/appearance.hpp"

namespace rig::render {

//! What a pixel shows; written to the optional label image (ground truth for perception tests).
enum class Label : std::uint8_t {
  ground = 0,
  marking = 1,
  sky = 2,
  landing_pattern = 3,  //!< the platform's top (white or black)
  vehicle = 4,
  disk = 5,
  orange_object = 6,
  drop_box = 7,
  mav = 8,
  marker = 9,         //!< test markers
  outside_lens = 10,  //!< outside a fisheye's image circle
};

//! A rigid pose in the field frame.
struct Pose {
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();
};

struct HorizontalPatch {
  enum class Shape : std::uint8_t { rectangle, disk };
  enum class Material : std::uint8_t { solid, landing_pattern };
  Shape shape = Shape::rectangle;
  Material material = Material::solid;
  Eigen::Vector3d centre_world_m = Eigen::Vector3d::Zero();  //!< z is the patch's height [m]
  double yaw_rad = 0;   //!< rotation of the patch's x axis from field x [rad]
  double half_x_m = 0;  //!< rectangle half length; disk radius [m]
  double half_y_m = 0;  //!< rectangle half width [m]
  Colour albedo{1, 1, 1};
  Label label = Label::marker;
};

struct VerticalWall {
  Eigen::Vector2d a_world_m = Eigen::Vector2d::Zero();  //!< one bottom edge end (x, y) [m]
  Eigen::Vector2d b_world_m = Eigen::Vector2d::Zero();  //!< other end [m]
  double z_bottom_m = 0, z_top_m = 0;
  Colour albedo{1, 1, 1};
  Label label = Label::vehicle;
};

struct Scene {
  std::vector<HorizontalPatch> patches;
  std::vector<VerticalWall> walls;
  const LandingPattern* pattern =
      nullptr;  //!< for landing_pattern patches (must outlive the scene)
};

//! The landing vehicle: platform top with the pattern at pattern.platform_height_m and
//! a box body below it, centred at (x, y) with heading `yaw_rad`.
void add_landing_vehicle(Scene& scene, const LandingPattern& pattern,
                         const Eigen::Vector2d& p_world_m, double yaw_rad);
//! A flat disk (e.g. 0.2 m diameter) whose top is at p_world_m.z().
void add_disk(Scene& scene, const Eigen::Vector3d& p_world_m, double diameter_m,
              const Colour& albedo);
//! A large object lying flat (e.g. 2 m x 0.2 m orange), top at p_world_m.z().
void add_flat_object(Scene& scene, const Eigen::Vector3d& p_world_m, double yaw_rad,
                     double length_m, double width_m, const Colour& albedo,
                     Label label = Label::orange_object);
//! An open drop box: four walls of `wall_height_m` and its floor.
void add_drop_box(Scene& scene, const Eigen::Vector2d& p_world_m, double yaw_rad, double size_m,
                  double wall_height_m, const Colour& albedo);
//! Another MAV as a dark disk of `diameter_m` at its position (seen from above or below).
void add_mav(Scene& scene, const Eigen::Vector3d& p_world_m, double diameter_m,
             const Colour& albedo);

}  // namespace rig::render
