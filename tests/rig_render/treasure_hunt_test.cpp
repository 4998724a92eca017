// The Challenge 3 look (models/render/treasure_hunt_scene.yaml): the file loads with the
// rules' sizes and the disks' colours of models/arenas/treasure_hunt_disks.yaml, a bad
// value or an unknown key is refused naming the file, the line and the key, and the
// builders put the objects where they are asked to (start zone outline, drop box).
#include "rig/render/treasure_hunt.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include "firmware_bridge/params/parameter_file.hpp"
#include "outline_truth.hpp"
#include "rig/render/renderer.hpp"
#include "test_support.hpp"

namespace rig::render {
namespace {

using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;

std::filesystem::path look_file() {
  return test::models_dir() / "render" / "treasure_hunt_scene.yaml";
}

TEST(TreasureHuntLook, LoadsTheRulesSizesAndTheDisksColours) {
  const TreasureHuntLook look = load_treasure_hunt_look(look_file());
  EXPECT_DOUBLE_EQ(look.disk_diameter_m, 0.2);
  EXPECT_DOUBLE_EQ(look.orange_length_m, 2.0);
  EXPECT_DOUBLE_EQ(look.orange_width_m, 0.2);
  EXPECT_DOUBLE_EQ(look.drop_box_size_x_m, 1.0);
  EXPECT_DOUBLE_EQ(look.drop_box_size_y_m, 1.0);
  EXPECT_DOUBLE_EQ(look.start_zone_size_m, 10.0);
  EXPECT_GT(look.base_size_m, look.disk_diameter_m);
  // Every disk placement's colour is its class's albedo here.
  const auto disks =
      ParameterNode::load_file(test::models_dir() / "arenas" / "treasure_hunt_disks.yaml");
  const std::map<std::string, DiskColour> classes = {{"red", DiskColour::red},
                                                     {"green", DiskColour::green},
                                                     {"blue", DiskColour::blue},
                                                     {"yellow", DiskColour::yellow}};
  const auto placements = disks.child("placements");
  ASSERT_GT(placements.size(), 0u);
  for (std::size_t i = 0; i < placements.size(); ++i) {
    const auto p = placements.element(i);
    const auto rgb = p.numbers("rgb", 3);
    const Colour& albedo = look.disk(classes.at(p.text("colour")));
    for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(albedo[c], static_cast<float>(rgb[c])) << i;
  }
  EXPECT_DOUBLE_EQ(look.disk_thickness_m, disks.child("disk").number("thickness_m"));
}

// A copy of the file with one line replaced; the error must name the file, the line and
// the key.
void expect_refused(const std::string& key, const std::string& replacement,
                    const std::string& expected_key) {
  std::ifstream in(look_file());
  std::string text, line;
  int number = 0, replaced_line = 0;
  while (std::getline(in, line)) {
    ++number;
    if (replaced_line == 0 && line.find("  " + key + ":") == 0) {
      line = replacement;
      replaced_line = number;
    }
    text += line + "\n";
  }
  ASSERT_GT(replaced_line, 0) << key;
  const auto path = std::filesystem::temp_directory_path() / "treasure_hunt_bad.yaml";
  std::ofstream(path) << text;
  try {
    load_treasure_hunt_look(path);
    ADD_FAILURE() << "accepted " << replacement;
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string() + ":" + std::to_string(replaced_line)), std::string::npos)
        << what;
    EXPECT_NE(what.find(expected_key), std::string::npos) << what;
  }
  std::filesystem::remove(path);
}

TEST(TreasureHuntLook, RefusesBadValuesNamingFileLineAndKey) {
  expect_refused("red", "  red: {value: [1.5, 0.08, 0.06], unit: \"1\", description: too bright}",
                 "red");
  expect_refused("size_x_m",
                 "  size_x_m: {value: 30.0, unit: m, min: 0.05, max: 50.0, description: too big}",
                 "size_x_m");
  expect_refused("line_width_m",
                 "  line_wdth_m: {value: 0.1, unit: m, min: 0.0, max: 1.0, description: typo}",
                 "line_wdth_m");
}

TEST(TreasureHuntLook, FloorColourIsOptional) {
  std::ifstream in(look_file());
  std::string text, line;
  while (std::getline(in, line)) {
    if (line.find("  floor_albedo:") != 0) text += line + "\n";
  }
  const auto path = std::filesystem::temp_directory_path() / "treasure_hunt_no_floor.yaml";
  std::ofstream(path) << text;
  const TreasureHuntLook look = load_treasure_hunt_look(path);
  std::filesystem::remove(path);
  EXPECT_TRUE(look.drop_box_floor_albedo.isApprox(look.drop_box_wall_albedo * 0.6f));
}

TEST(TreasureHuntLook, StartZoneOutlineIsPaintedOnTheZonesEdge) {
  const TreasureHuntLook look = load_treasure_hunt_look(look_file());
  const Eigen::Vector2d centre(-30.0, 20.0);
  constexpr double kYaw = 0.3;
  const auto marks = start_zone_markings(look, centre, kYaw);
  ASSERT_EQ(marks.size(), 4u);
  const MarkingMap map(marks, 0.02);
  const Eigen::Vector2d ex(std::cos(kYaw), std::sin(kYaw)), ey(-ex.y(), ex.x());
  const double half = look.start_zone_size_m / 2, w = look.start_zone_line_width_m;
  auto at = [&](double x, double y) {
    const Eigen::Vector2d p = centre + x * ex + y * ey;
    return map.index_at(static_cast<float>(p.x()), static_cast<float>(p.y()));
  };
  for (const double along : {-3.0, 0.0, 2.5}) {
    EXPECT_NE(at(half - w / 2, along), 0) << along;  // on each side's line
    EXPECT_NE(at(along, -(half - w / 2)), 0) << along;
    EXPECT_EQ(at(half + 0.05, along), 0) << "outside the zone";
    EXPECT_EQ(at(half - w - 0.05, along), 0) << "inside the line";
  }
  EXPECT_EQ(at(0.0, 0.0), 0);
  EXPECT_EQ(map.palette().back(), look.start_zone_colour);
}

TEST(TreasureHuntLook, BuildersPutTheObjectsWhereAsked) {
  const TreasureHuntLook look = load_treasure_hunt_look(look_file());
  Scene scene;
  add_treasure_disk(scene, look, DiskColour::blue, {1.0, 2.0});
  ASSERT_EQ(scene.patches.size(), 1u);
  EXPECT_EQ(scene.patches[0].label, Label::disk);
  EXPECT_DOUBLE_EQ(scene.patches[0].centre_world_m.z(), look.disk_thickness_m);
  EXPECT_EQ(scene.patches[0].albedo, look.disk(DiskColour::blue));
  add_orange_object(scene, look, {3.0, 4.0}, 0.5);
  EXPECT_EQ(scene.patches.back().label, Label::orange_object);
  EXPECT_DOUBLE_EQ(scene.patches.back().half_x_m, look.orange_length_m / 2);
  add_treasure_drop_box(scene, look, {5.0, 6.0}, 0.2);
  EXPECT_EQ(scene.walls.size(), 4u);
  EXPECT_EQ(scene.patches.back().albedo, look.drop_box_floor_albedo);
  add_treasure_disk_on_base(scene, look, DiskColour::yellow, {7.0, 8.0}, 0.1);
  EXPECT_EQ(scene.walls.size(), 8u);
  EXPECT_DOUBLE_EQ(scene.patches.back().centre_world_m.z(),
                   look.base_height_m + look.disk_thickness_m);
  add_other_mav(scene, look, {1.0, 1.0, 6.0});
  EXPECT_EQ(scene.patches.back().label, Label::mav);
  ASSERT_EQ(scene.shadow_casters.size(), 1u);
  EXPECT_DOUBLE_EQ(scene.shadow_casters[0].radius_m, look.mav_diameter_m / 2);
}

// The drop box of the look, rendered: its floor and walls where OpenCV projects the box.
TEST(TreasureHuntLook, DropBoxIsWhereOpenCvProjectsIt) {
  TreasureHuntLook look = load_treasure_hunt_look(look_file());
  look.drop_box_size_x_m = 1.2;  // rectangular
  GroundAppearance ground;
  ground.sand_model.tile_texels = 256;
  build_ground_appearance(ground);
  const CameraConfig cam = load_camera_config(test::camera_file("picking_colour"), 0.5);
  Renderer renderer(cam, ground);
  const Pose mav = test::pose_of({0.0, 0.0, 6.0, 0.0, 0.05, 0.0});
  const Eigen::Vector2d p(1.5, -0.8);
  constexpr double kYaw = 0.4;
  Scene scene;
  add_treasure_drop_box(scene, look, p, kYaw);
  RadianceImage image;
  std::vector<Label> labels;
  renderer.render(scene, mav, image, &labels);
  const Eigen::Vector3d ex(std::cos(kYaw), std::sin(kYaw), 0), ey(-ex.y(), ex.x(), 0);
  std::vector<Eigen::Vector3d> top, box;
  for (const auto& [sx, sy] :
       {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}}) {
    const Eigen::Vector3d corner = Eigen::Vector3d(p.x(), p.y(), 0) +
                                   look.drop_box_size_x_m / 2 * sx * ex +
                                   look.drop_box_size_y_m / 2 * sy * ey;
    top.push_back(corner + Eigen::Vector3d(0, 0, look.drop_box_wall_height_m));
    box.push_back(corner);
    box.push_back(top.back());
  }
  const Pose cam_pose = renderer.camera_pose(mav);
  const int w = renderer.width(), h = renderer.height();
  const auto inside_rim = test::compare_with_outline(
      labels, {Label::drop_box},
      test::outline_mask(w, h, test::opencv_project(cam.lens, cam_pose, top)));
  EXPECT_GT(inside_rim.inside, 1000);
  EXPECT_EQ(inside_rim.inside_unlabelled, 0) << "within the rim: walls or floor";
  const auto hull = test::compare_with_outline(
      labels, {Label::drop_box},
      test::hull_mask(w, h, test::opencv_project(cam.lens, cam_pose, box)));
  EXPECT_EQ(hull.labelled_outside, 0);
}

}  // namespace
}  // namespace rig::render
