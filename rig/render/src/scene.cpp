#include "rig/render/scene.hpp"

#include <cmath>
#include <numbers>

namespace rig::render {

namespace {
// A box's four vertical sides around a centre with heading `yaw`.
void add_box_walls(Scene& scene, const Eigen::Vector2d& centre, double yaw, double half_x,
                   double half_y, double z_bottom, double z_top, const Colour& albedo,
                   Label label) {
  const Eigen::Vector2d ex(std::cos(yaw), std::sin(yaw));
  const Eigen::Vector2d ey(-ex.y(), ex.x());
  const Eigen::Vector2d corners[4] = {
      centre + half_x * ex + half_y * ey, centre - half_x * ex + half_y * ey,
      centre - half_x * ex - half_y * ey, centre + half_x * ex - half_y * ey};
  for (int i = 0; i < 4; ++i) {
    scene.walls.push_back({corners[i], corners[(i + 1) % 4], z_bottom, z_top, albedo, label});
  }
}
}  // namespace

void add_landing_vehicle(Scene& scene, const LandingPattern& pattern,
                         const Eigen::Vector2d& p_world_m, double yaw_rad) {
  scene.pattern = &pattern;
  HorizontalPatch top;
  top.shape = HorizontalPatch::Shape::rectangle;
  top.material = HorizontalPatch::Material::landing_pattern;
  top.centre_world_m = Eigen::Vector3d(p_world_m.x(), p_world_m.y(), pattern.platform_height_m);
  top.yaw_rad = yaw_rad;
  top.half_x_m = pattern.platform_size_x_m / 2;
  top.half_y_m = pattern.platform_size_y_m / 2;
  top.albedo = pattern.white;
  top.label = Label::landing_pattern;
  scene.patches.push_back(top);
  // The body stands just below the platform so that the platform's edge is the platform's.
  const double body_top = pattern.platform_height_m * 0.98;
  HorizontalPatch roof = top;
  roof.material = HorizontalPatch::Material::solid;
  roof.centre_world_m.z() = body_top;
  roof.half_x_m = pattern.vehicle_length_m / 2;
  roof.half_y_m = pattern.vehicle_width_m / 2;
  roof.albedo = pattern.vehicle;
  roof.label = Label::vehicle;
  scene.patches.push_back(roof);
  add_box_walls(scene, p_world_m, yaw_rad, roof.half_x_m, roof.half_y_m, 0.0, body_top,
                pattern.vehicle, Label::vehicle);
}

void add_disk(Scene& scene, const Eigen::Vector3d& p_world_m, double diameter_m,
              const Colour& albedo) {
  HorizontalPatch d;
  d.shape = HorizontalPatch::Shape::disk;
  d.centre_world_m = p_world_m;
  d.half_x_m = diameter_m / 2;
  d.albedo = albedo;
  d.label = Label::disk;
  scene.patches.push_back(d);
}

void add_flat_object(Scene& scene, const Eigen::Vector3d& p_world_m, double yaw_rad,
                     double length_m, double width_m, const Colour& albedo, Label label) {
  HorizontalPatch r;
  r.centre_world_m = p_world_m;
  r.yaw_rad = yaw_rad;
  r.half_x_m = length_m / 2;
  r.half_y_m = width_m / 2;
  r.albedo = albedo;
  r.label = label;
  scene.patches.push_back(r);
}

void add_drop_box(Scene& scene, const Eigen::Vector2d& p_world_m, double yaw_rad, double size_m,
                  double wall_height_m, const Colour& albedo) {
  add_box_walls(scene, p_world_m, yaw_rad, size_m / 2, size_m / 2, 0.0, wall_height_m, albedo,
                Label::drop_box);
  // The floor, slightly above the ground so it wins over the sand.
  add_flat_object(scene, Eigen::Vector3d(p_world_m.x(), p_world_m.y(), 0.005), yaw_rad, size_m,
                  size_m, albedo * 0.6f, Label::drop_box);
}

void add_mav(Scene& scene, const Eigen::Vector3d& p_world_m, double diameter_m,
             const Colour& albedo) {
  HorizontalPatch m;
  m.shape = HorizontalPatch::Shape::disk;
  m.centre_world_m = p_world_m;
  m.half_x_m = diameter_m / 2;
  m.albedo = albedo;
  m.label = Label::mav;
  scene.patches.push_back(m);
}

void add_mav_shadow(Scene& scene, const Eigen::Vector3d& p_mav_world_m, double diameter_m) {
  scene.shadow_casters.push_back({p_mav_world_m, diameter_m / 2});
}

std::optional<Eigen::Vector2d> shadow_on_ground(const Lighting& lighting,
                                                const Eigen::Vector3d& p_world_m) {
  const Eigen::Vector3d sun = lighting.sun_direction_world.normalized();
  if (!(sun.z() > 0.0)) return std::nullopt;
  return Eigen::Vector2d(p_world_m.head<2>() - p_world_m.z() / sun.z() * sun.head<2>());
}

void add_drop_box(Scene& scene, const Eigen::Vector2d& p_world_m, double yaw_rad, double size_x_m,
                  double size_y_m, double wall_height_m, const Colour& wall_albedo,
                  const Colour& floor_albedo) {
  add_box_walls(scene, p_world_m, yaw_rad, size_x_m / 2, size_y_m / 2, 0.0, wall_height_m,
                wall_albedo, Label::drop_box);
  // The floor, slightly above the ground so it wins over the sand.
  add_flat_object(scene, Eigen::Vector3d(p_world_m.x(), p_world_m.y(), 0.005), yaw_rad, size_x_m,
                  size_y_m, floor_albedo, Label::drop_box);
}

void add_moving_base(Scene& scene, const Eigen::Vector3d& p_world_m, double base_size_m,
                     double base_height_m, const Colour& base_albedo, double yaw_rad) {
  const double half = base_size_m / 2;
  const double top = p_world_m.z() + base_height_m;
  add_flat_object(scene, Eigen::Vector3d(p_world_m.x(), p_world_m.y(), top), yaw_rad, base_size_m,
                  base_size_m, base_albedo, Label::disk_base);
  add_box_walls(scene, p_world_m.head<2>(), yaw_rad, half, half, p_world_m.z(), top, base_albedo,
                Label::disk_base);
}

void add_disk_on_base(Scene& scene, const Eigen::Vector3d& p_world_m, double base_size_m,
                      double base_height_m, double disk_diameter_m, const Colour& disk_albedo,
                      const Colour& base_albedo, double yaw_rad, double disk_thickness_m) {
  add_moving_base(scene, p_world_m, base_size_m, base_height_m, base_albedo, yaw_rad);
  const double top = p_world_m.z() + base_height_m;
  add_disk(scene, Eigen::Vector3d(p_world_m.x(), p_world_m.y(), top + disk_thickness_m),
           disk_diameter_m, disk_albedo);
}

void add_held_disk(Scene& scene, const Pose& mav_pose, const Eigen::Vector3d& p_magnet_body_m,
                   double diameter_m, const Colour& albedo, const GripperLook* gripper) {
  const Eigen::Vector3d magnet = mav_pose.p_world_m + mav_pose.q_world_body * p_magnet_body_m;
  add_disk(scene, magnet, diameter_m, albedo);  // its top touches the magnet's face
  scene.shadow_casters.push_back({magnet, diameter_m / 2});
  if (!gripper) return;
  // The gripper hangs on a ball joint: the magnet sits level, the rod straight up from it.
  // Both turn with the MAV's heading, so the rod's broad side faces the camera ahead of it.
  const Eigen::Vector3d forward = mav_pose.q_world_body * Eigen::Vector3d::UnitX();
  const double yaw = std::atan2(forward.y(), forward.x());
  const double magnet_top = magnet.z() + gripper->magnet_thickness_m;
  add_flat_object(scene, Eigen::Vector3d(magnet.x(), magnet.y(), magnet_top), yaw,
                  gripper->magnet_face_m, gripper->magnet_face_m, gripper->albedo, Label::gripper);
  add_box_walls(scene, magnet.head<2>(), yaw, gripper->magnet_face_m / 2,
                gripper->magnet_face_m / 2, magnet.z(), magnet_top, gripper->albedo,
                Label::gripper);
  // The rod as two crossed vertical strips (a flat primitive for a cylinder: its width
  // seen from any side is between rod_width/sqrt(2) and rod_width).
  const double rod_top = magnet.z() + gripper->rod_length_m;
  for (const double angle : {yaw, yaw + std::numbers::pi / 2}) {
    const Eigen::Vector2d across =
        gripper->rod_width_m / 2 * Eigen::Vector2d(-std::sin(angle), std::cos(angle));
    scene.walls.push_back({magnet.head<2>() - across, magnet.head<2>() + across, magnet_top,
                           rod_top, gripper->albedo, Label::gripper});
  }
}

}  // namespace rig::render
