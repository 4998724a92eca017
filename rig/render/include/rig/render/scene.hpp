#pragma once
// A frame's scene as plain data, in the field frame (z up): the ground plane
// is implicit; everything above it is a small set of flat primitives, which is
// all the arena needs and keeps ray casting exact and cheap:
//
//   HorizontalPatch  a rectangle or disk in the plane z = height (platform top,
//                    disks, the orange objects, the drop box floor, a MAV seen from below)
//   VerticalWall     a vertical rectangle between two ground points and two heights
//                    (vehicle sides, drop box walls, a disk's base, the gripper's rod)
//   ShadowCaster     a horizontal disk that keeps the sun off whatever lies below it
//                    along the sun's direction (a MAV, a held disk); it is not drawn
//
// The builders below turn arena objects into primitives; an adapter in the rig
// fills a Scene from the world state every frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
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
  shadow = 11,        //!< sand or paint in a ShadowCaster's shadow (objects keep their label)
  gripper = 12,       //!< the gripper's magnet and rod under the camera's own MAV
  disk_base = 13,     //!< the moving platform a disk lies on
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

//! A horizontal disk that shades what lies under it along the sun's direction: every
//! surface point whose ray towards the sun passes through the disk is lit by the sky only.
struct ShadowCaster {
  Eigen::Vector3d centre_world_m = Eigen::Vector3d::Zero();  //!< z is the disk's height [m]
  double radius_m = 0;                                       //!< [m]
};

struct Scene {
  std::vector<HorizontalPatch> patches;
  std::vector<VerticalWall> walls;
  std::vector<ShadowCaster> shadow_casters;  //!< at most kMaxShadowCasters are drawn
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

//! Shadow casters beyond this many are ignored by the renderer.
inline constexpr std::size_t kMaxShadowCasters = 32;

//! The shadow of a MAV: a ShadowCaster of `diameter_m` at the MAV's centre. The renderer
//! darkens every surface under it along the sun (sand, paint, disks, walls; a shadowed
//! glint goes out) to what the sky alone lights, and labels shadowed ground Label::shadow.
//! Add it for the camera's own MAV too: its shadow is in the down camera's view.
void add_mav_shadow(Scene& scene, const Eigen::Vector3d& p_mav_world_m, double diameter_m);

//! Where the centre of a shadow cast by a point at `p_world_m` falls on the ground z = 0
//! (along the direction away from the sun); nullopt when the sun is not above the horizon.
std::optional<Eigen::Vector2d> shadow_on_ground(const Lighting& lighting,
                                                const Eigen::Vector3d& p_world_m);

//! An open drop box of `size_x_m` x `size_y_m` (outer walls, along its yaw and across),
//! walls of `wall_height_m` coloured `wall_albedo`, its floor `floor_albedo`.
void add_drop_box(Scene& scene, const Eigen::Vector2d& p_world_m, double yaw_rad, double size_x_m,
                  double size_y_m, double wall_height_m, const Colour& wall_albedo,
                  const Colour& floor_albedo);

//! A moving base without its disk (picked, or fallen off): the square platform of
//! add_disk_on_base, footprint centred at p_world_m.
void add_moving_base(Scene& scene, const Eigen::Vector3d& p_world_m, double base_size_m,
                     double base_height_m, const Colour& base_albedo, double yaw_rad = 0.0);

//! A disk lying on a moving base: a square platform of side `base_size_m` and height
//! `base_height_m` (top and four sides, Label::disk_base) standing on the ground at
//! p_world_m (its footprint's centre; z is the ground's height, normally 0), with the disk
//! (top `disk_thickness_m` above the platform) at its centre. The scene is one instant:
//! moving the base is the world's job.
void add_disk_on_base(Scene& scene, const Eigen::Vector3d& p_world_m, double base_size_m,
                      double base_height_m, double disk_diameter_m, const Colour& disk_albedo,
                      const Colour& base_albedo, double yaw_rad = 0.0,
                      double disk_thickness_m = 0.02);

//! How the gripper looks under the camera (its geometry is models/devices/gripper.yaml).
struct GripperLook {
  double magnet_face_m = 0.05;        //!< side of the magnet's square face [m]
  double magnet_thickness_m = 0.025;  //!< height of the magnet body [m]
  double rod_width_m = 0.024;         //!< the tube's diameter [m]
  double rod_length_m = 0.31;         //!< ball joint centre to magnet face, extended [m]
  Colour albedo{0.12f, 0.12f, 0.13f};
};

//! The magnet face's default position in the picking MAV's body frame (FLU) [m]: straight
//! under the gripper's ball joint (models/vehicles/picking_payload.yaml, pivot_p_body_m
//! (0, 0, -0.08)) at the extended rod length 0.31 m (models/devices/gripper.yaml), so
//! 0.29 m below and 0.1 m behind the picking colour camera (models/cameras/picking_colour.yaml).
inline const Eigen::Vector3d kDefaultMagnetBody_m{0.0, 0.0, -0.39};

//! The disk held by the gripper of the MAV at `mav_pose`: a horizontal disk of `diameter_m`
//! whose top touches the magnet face at `p_magnet_body_m` (body frame FLU; the gripper
//! hangs on a ball joint, so the disk stays level, and the rig may pass the magnet's true
//! position mapped into the body frame), with the magnet and the visible part of the rod
//! (Label::gripper) on it when `gripper` is given, and the disk's ShadowCaster. The
//! disk is Label::disk. Seen from the picking colour camera at the default position it
//! covers a sixth of the image (the lower middle, from the centre to the bottom edge), as on
//! the aircraft.
void add_held_disk(Scene& scene, const Pose& mav_pose, const Eigen::Vector3d& p_magnet_body_m,
                   double diameter_m, const Colour& albedo, const GripperLook* gripper = nullptr);

}  // namespace rig::render
