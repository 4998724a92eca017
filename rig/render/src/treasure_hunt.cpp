#include "rig/render/treasure_hunt.hpp"

#include <cmath>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::render {

using firmware_bridge::params::ParameterNode;

namespace {

Colour load_albedo(const ParameterNode& node, const std::string& key) {
  const auto v = node.numbers(key, 3);
  for (const double c : v) {
    if (c < 0.0 || c > 1.0) node.fail(key, "three albedos (red, green, blue) in [0, 1]");
  }
  return Colour(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
}

}  // namespace

TreasureHuntLook load_treasure_hunt_look(const std::filesystem::path& path) {
  const ParameterNode root = ParameterNode::load_file(path);
  root.expect_keys(
      {"disks", "orange_object", "drop_box", "moving_base", "start_zone", "mav", "gripper"});
  TreasureHuntLook look;

  const ParameterNode disks = root.child("disks");
  disks.expect_keys({"diameter_m", "thickness_m", "red", "green", "blue", "yellow"});
  look.disk_diameter_m = disks.number("diameter_m", 0.01, 2.0);
  look.disk_thickness_m = disks.number("thickness_m", 0.0, 0.5);
  look.disk_albedo[0] = load_albedo(disks, "red");
  look.disk_albedo[1] = load_albedo(disks, "green");
  look.disk_albedo[2] = load_albedo(disks, "blue");
  look.disk_albedo[3] = load_albedo(disks, "yellow");

  const ParameterNode orange = root.child("orange_object");
  orange.expect_keys({"length_m", "width_m", "thickness_m", "albedo"});
  look.orange_length_m = orange.number("length_m", 0.01, 20.0);
  look.orange_width_m = orange.number("width_m", 0.01, 20.0);
  look.orange_thickness_m = orange.number("thickness_m", 0.0, 1.0);
  look.orange_albedo = load_albedo(orange, "albedo");

  const ParameterNode box = root.child("drop_box");
  box.expect_keys({"size_x_m", "size_y_m", "wall_height_m", "wall_albedo", "floor_albedo"});
  look.drop_box_size_x_m = box.number("size_x_m", 0.05, 20.0);
  look.drop_box_size_y_m = box.number("size_y_m", 0.05, 20.0);
  look.drop_box_wall_height_m = box.number("wall_height_m", 0.01, 5.0);
  look.drop_box_wall_albedo = load_albedo(box, "wall_albedo");
  // The floor's colour is optional: by default the walls' colour in the box's own shade.
  look.drop_box_floor_albedo = box.has("floor_albedo") ? load_albedo(box, "floor_albedo")
                                                       : Colour(look.drop_box_wall_albedo * 0.6f);

  const ParameterNode base = root.child("moving_base");
  base.expect_keys({"size_m", "height_m", "albedo"});
  look.base_size_m = base.number("size_m", 0.05, 10.0);
  look.base_height_m = base.number("height_m", 0.0, 5.0);
  look.base_albedo = load_albedo(base, "albedo");
  if (look.base_size_m < look.disk_diameter_m) base.fail("size_m", "a base the disk fits on");

  const ParameterNode zone = root.child("start_zone");
  zone.expect_keys({"size_m", "line_width_m", "colour"});
  look.start_zone_size_m = zone.number("size_m", 0.5, 100.0);
  look.start_zone_line_width_m = zone.number("line_width_m", 0.005, 2.0);
  look.start_zone_colour = load_albedo(zone, "colour");
  if (2 * look.start_zone_line_width_m >= look.start_zone_size_m) {
    zone.fail("line_width_m", "a line narrower than half the zone's size");
  }

  const ParameterNode mav = root.child("mav");
  mav.expect_keys({"diameter_m", "albedo"});
  look.mav_diameter_m = mav.number("diameter_m", 0.05, 5.0);
  look.mav_albedo = load_albedo(mav, "albedo");

  const ParameterNode gripper = root.child("gripper");
  gripper.expect_keys({"albedo"});
  look.gripper.albedo = load_albedo(gripper, "albedo");
  return look;
}

void add_treasure_disk(Scene& scene, const TreasureHuntLook& look, DiskColour colour,
                       const Eigen::Vector2d& p_world_m) {
  add_disk(scene, Eigen::Vector3d(p_world_m.x(), p_world_m.y(), look.disk_thickness_m),
           look.disk_diameter_m, look.disk(colour));
}

void add_treasure_disk_on_base(Scene& scene, const TreasureHuntLook& look, DiskColour colour,
                               const Eigen::Vector2d& p_world_m, double yaw_rad) {
  add_disk_on_base(scene, Eigen::Vector3d(p_world_m.x(), p_world_m.y(), 0.0), look.base_size_m,
                   look.base_height_m, look.disk_diameter_m, look.disk(colour), look.base_albedo,
                   yaw_rad, look.disk_thickness_m);
}

void add_orange_object(Scene& scene, const TreasureHuntLook& look, const Eigen::Vector2d& p_world_m,
                       double yaw_rad) {
  add_flat_object(scene, Eigen::Vector3d(p_world_m.x(), p_world_m.y(), look.orange_thickness_m),
                  yaw_rad, look.orange_length_m, look.orange_width_m, look.orange_albedo,
                  Label::orange_object);
}

void add_treasure_drop_box(Scene& scene, const TreasureHuntLook& look,
                           const Eigen::Vector2d& p_world_m, double yaw_rad) {
  add_drop_box(scene, p_world_m, yaw_rad, look.drop_box_size_x_m, look.drop_box_size_y_m,
               look.drop_box_wall_height_m, look.drop_box_wall_albedo, look.drop_box_floor_albedo);
}

void add_other_mav(Scene& scene, const TreasureHuntLook& look, const Eigen::Vector3d& p_world_m) {
  add_mav(scene, p_world_m, look.mav_diameter_m, look.mav_albedo);
  add_mav_shadow(scene, p_world_m, look.mav_diameter_m);
}

void add_treasure_held_disk(Scene& scene, const TreasureHuntLook& look, DiskColour colour,
                            const Pose& mav_pose) {
  add_held_disk(scene, mav_pose, kDefaultMagnetBody_m, look.disk_diameter_m, look.disk(colour),
                &look.gripper);
}

std::vector<Marking> start_zone_markings(const TreasureHuntLook& look,
                                         const Eigen::Vector2d& centre_world_m, double yaw_rad) {
  // Four segments along the square's sides, the line's outer edge on the zone's edge; each
  // runs the full side so that the corners are filled.
  const double w = look.start_zone_line_width_m;
  const double h = look.start_zone_size_m / 2 - w / 2;  // centre line of each side
  const Eigen::Vector2d ex(std::cos(yaw_rad), std::sin(yaw_rad)), ey(-ex.y(), ex.x());
  const Eigen::Vector2d corners[4] = {
      centre_world_m + h * ex + h * ey, centre_world_m - h * ex + h * ey,
      centre_world_m - h * ex - h * ey, centre_world_m + h * ex - h * ey};
  std::vector<Marking> out;
  for (int i = 0; i < 4; ++i) {
    Marking m;
    m.kind = Marking::Kind::segment;
    m.a_world_m = corners[i];
    m.b_world_m = corners[(i + 1) % 4];
    m.width_m = w;
    m.colour = look.start_zone_colour;
    out.push_back(m);
  }
  return out;
}

}  // namespace rig::render
