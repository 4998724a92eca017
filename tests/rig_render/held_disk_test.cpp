// The disk hanging from the gripper and the disks on moving bases: the labelled pixels
// are where OpenCV projects their outlines (cv::projectPoints with the picking camera's
// lens), the held disk a few decimetres under the lens covers a large part of the
// colour camera's image, and the default magnet position follows the gripper's files.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "firmware_bridge/params/parameter_file.hpp"
#include "outline_truth.hpp"
#include "rig/render/renderer.hpp"
#include "test_support.hpp"

namespace rig::render {
namespace {

using firmware_bridge::params::ParameterNode;
using test::circle_outline;
using test::compare_with_outline;
using test::opencv_project;
using test::outline_mask;

constexpr double kDiskDiameter_m = 0.2;

GroundAppearance plain_ground() {
  GroundAppearance g;
  g.sand_model.tile_texels = 256;
  build_ground_appearance(g);
  return g;
}

class HeldDisk : public ::testing::TestWithParam<double> {};  // resolution scale

TEST_P(HeldDisk, LabelledPixelsAreWhereOpenCvProjectsTheDisk) {
  const GroundAppearance ground = plain_ground();
  const CameraConfig cam = load_camera_config(test::camera_file("picking_colour"), GetParam());
  Renderer renderer(cam, ground);
  // Flying at 4 m, tilted as when braking and turning.
  const Pose mav = test::pose_of({2.0, 3.0, 4.0, 0.4, 0.06, -0.04});
  Scene scene;
  add_held_disk(scene, mav, kDefaultMagnetBody_m, kDiskDiameter_m, {0.8f, 0.08f, 0.06f});
  RadianceImage image;
  std::vector<Label> labels;
  renderer.render(scene, mav, image, &labels);

  const Pose cam_pose = renderer.camera_pose(mav);
  const Eigen::Vector3d top = mav.p_world_m + mav.q_world_body * kDefaultMagnetBody_m;
  const double range = (top - cam_pose.p_world_m).norm();
  EXPECT_GT(range, 0.2);
  EXPECT_LT(range, 0.4) << "the disk hangs a few decimetres under the lens";
  const auto mask =
      outline_mask(renderer.width(), renderer.height(),
                   opencv_project(cam.lens, cam_pose, circle_outline(top, kDiskDiameter_m / 2)));
  const auto c = compare_with_outline(labels, {Label::disk}, mask);
  EXPECT_EQ(c.labelled_outside, 0);
  EXPECT_EQ(c.inside_unlabelled, 0);
  const double image_px = static_cast<double>(renderer.width()) * renderer.height();
  EXPECT_GT(c.labelled / image_px, 0.15) << "large in view, as on the aircraft";
  EXPECT_NEAR(c.labelled, c.inside, 0.01 * c.inside);
}

INSTANTIATE_TEST_SUITE_P(Scales, HeldDisk, ::testing::Values(0.5, 1.0));

TEST(HeldDiskGripper, MagnetAndRodCoverTheDisksMiddleAndNothingLeavesItsOutline) {
  const GroundAppearance ground = plain_ground();
  const CameraConfig cam = load_camera_config(test::camera_file("picking_colour"), 0.5);
  Renderer renderer(cam, ground);
  const Pose mav = test::pose_of({-5.0, 1.0, 3.0, -1.2, -0.03, 0.05});
  Scene scene;
  GripperLook gripper;
  add_held_disk(scene, mav, kDefaultMagnetBody_m, kDiskDiameter_m, {0.06f, 0.55f, 0.1f}, &gripper);
  RadianceImage image;
  std::vector<Label> labels;
  renderer.render(scene, mav, image, &labels);
  const Pose cam_pose = renderer.camera_pose(mav);
  const Eigen::Vector3d top = mav.p_world_m + mav.q_world_body * kDefaultMagnetBody_m;
  const auto mask =
      outline_mask(renderer.width(), renderer.height(),
                   opencv_project(cam.lens, cam_pose, circle_outline(top, kDiskDiameter_m / 2)));
  const auto disk = compare_with_outline(labels, {Label::disk}, mask);
  EXPECT_EQ(disk.labelled_outside, 0);
  const auto both = compare_with_outline(labels, {Label::disk, Label::gripper}, mask);
  EXPECT_EQ(both.inside_unlabelled, 0) << "the gripper covers the disk, nothing else does";
  const int gripper_pixels = both.labelled - disk.labelled;
  EXPECT_GT(gripper_pixels, 0.02 * disk.inside);
  EXPECT_LT(gripper_pixels, 0.4 * disk.inside);
  // The magnet's top centre is a gripper pixel.
  const Eigen::Vector3d magnet_top = top + Eigen::Vector3d(0, 0, gripper.magnet_thickness_m);
  const auto centre = opencv_project(cam.lens, cam_pose, {magnet_top})[0];
  const std::size_t i = static_cast<std::size_t>(std::lround(centre.y)) * renderer.width() +
                        static_cast<std::size_t>(std::lround(centre.x));
  EXPECT_EQ(labels[i], Label::gripper);
}

TEST(HeldDiskGripper, DefaultMagnetPositionFollowsTheGripperFiles) {
  const auto payload =
      ParameterNode::load_file(test::models_dir() / "vehicles" / "picking_payload.yaml");
  const auto pivot = payload.child("gripper").numbers("pivot_p_body_m", 3);
  const auto gripper = ParameterNode::load_file(test::models_dir() / "devices" / "gripper.yaml");
  const double rod = gripper.child("rod").number("length_extended_m");
  EXPECT_NEAR(kDefaultMagnetBody_m.x(), pivot[0], 1e-12);
  EXPECT_NEAR(kDefaultMagnetBody_m.y(), pivot[1], 1e-12);
  EXPECT_NEAR(kDefaultMagnetBody_m.z(), pivot[2] - rod, 1e-12) << "straight under the joint";
  const GripperLook look;
  EXPECT_DOUBLE_EQ(look.rod_length_m, rod);
  EXPECT_DOUBLE_EQ(look.magnet_face_m, gripper.child("magnet").number("face_size_m"));
  EXPECT_DOUBLE_EQ(look.magnet_thickness_m, gripper.child("magnet").number("thickness_m"));
  EXPECT_DOUBLE_EQ(look.rod_width_m, 2 * gripper.child("rod").number("tube_radius_m"));
  // The camera is above the magnet: the disk hangs in its view.
  const CameraConfig cam = load_camera_config(test::camera_file("picking_colour"));
  EXPECT_GT(cam.mount.p_body_camera_m.z(), kDefaultMagnetBody_m.z() + 0.2);
}

TEST(DiskOnBase, DiskAndPlatformAreWhereOpenCvProjectsThem) {
  const GroundAppearance ground = plain_ground();
  const CameraConfig cam = load_camera_config(test::camera_file("picking_colour"), 0.5);
  Renderer renderer(cam, ground);
  const Pose mav = test::pose_of({0.0, 0.0, 4.0, 0.2, 0.05, 0.02});
  constexpr double kBase_m = 0.6, kHeight_m = 0.2, kThickness_m = 0.02, kYaw_rad = 0.5;
  // Off to the side, so that two of the platform's walls are in view.
  const Eigen::Vector3d p(1.0, 1.5, 0.0);
  Scene scene;
  add_disk_on_base(scene, p, kBase_m, kHeight_m, kDiskDiameter_m, {0.9f, 0.78f, 0.05f},
                   {0.12f, 0.12f, 0.12f}, kYaw_rad, kThickness_m);
  RadianceImage image;
  std::vector<Label> labels;
  renderer.render(scene, mav, image, &labels);
  const Pose cam_pose = renderer.camera_pose(mav);
  const int w = renderer.width(), h = renderer.height();

  const Eigen::Vector3d disk_top = p + Eigen::Vector3d(0, 0, kHeight_m + kThickness_m);
  const auto disk = compare_with_outline(
      labels, {Label::disk},
      outline_mask(
          w, h, opencv_project(cam.lens, cam_pose, circle_outline(disk_top, kDiskDiameter_m / 2))));
  EXPECT_GT(disk.inside, 200);
  EXPECT_EQ(disk.labelled_outside, 0);
  EXPECT_EQ(disk.inside_unlabelled, 0);

  // The platform's top square is all base or disk; nothing of them lies outside the
  // projection of the platform's box (its eight corners' convex hull).
  const Eigen::Vector3d ex(std::cos(kYaw_rad), std::sin(kYaw_rad), 0), ey(-ex.y(), ex.x(), 0);
  std::vector<Eigen::Vector3d> top_square, box;
  for (const auto& [sx, sy] :
       {std::pair{1, 1}, std::pair{-1, 1}, std::pair{-1, -1}, std::pair{1, -1}}) {
    const Eigen::Vector3d corner = p + kBase_m / 2 * (sx * ex + sy * ey);
    top_square.push_back(corner + Eigen::Vector3d(0, 0, kHeight_m));
    box.push_back(corner);
    box.push_back(corner + Eigen::Vector3d(0, 0, kHeight_m));
  }
  const auto top =
      compare_with_outline(labels, {Label::disk_base, Label::disk},
                           outline_mask(w, h, opencv_project(cam.lens, cam_pose, top_square)));
  EXPECT_EQ(top.inside_unlabelled, 0);
  const auto hull =
      compare_with_outline(labels, {Label::disk_base, Label::disk},
                           test::hull_mask(w, h, opencv_project(cam.lens, cam_pose, box)));
  EXPECT_EQ(hull.labelled_outside, 0);
  EXPECT_GT(hull.labelled, top.inside + 100) << "a wall of the platform shows beside its top";
}

}  // namespace
}  // namespace rig::render
