// What the picking camera sees in a treasure hunt: the run's scene (RunWorld::scene_at)
// from the world's truth. A frame rendered 4 m above a static disk and above a disk
// riding its moving base (after the base has moved) has the disk's pixels where OpenCV
// projects the outline of the disk's true top face (cv::projectPoints with the camera's
// lens), and the drop box and the painted start zone are in the scene. A disk the
// gripper's magnet holds is drawn once, under the magnet's true face, with the gripper.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <filesystem>

#include "outline_truth.hpp"
#include "rig/app/scenario_builder.hpp"
#include "rig/render/camera_config.hpp"
#include "rig/render/renderer.hpp"

namespace {

namespace fs = std::filesystem;
namespace render = rig::render;
const fs::path kSource = HILRIG_TEST_SOURCE_DIR;

class TreasureHuntScene : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() / ("hilrig-th-scene-" + std::to_string(::getpid()));
    fs::remove_all(out_);
    fs::create_directories(out_);
  }
  void TearDown() override { fs::remove_all(out_); }
  fs::path out_;
};

// The disk's pixels in a frame from 4 m above it (a little off and tilted, as when
// approaching) against its projected outline.
void expect_disk_where_opencv_projects_it(const rig::app::RunWorld& w, std::size_t disk,
                                          const render::CameraConfig& cam) {
  const Eigen::Vector3d top = w.treasure_hunt->disks().top_centre_world_m(disk);
  render::Pose mav;
  mav.p_world_m = top + Eigen::Vector3d(0.3, -0.2, 4.0);
  mav.q_world_body = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY());
  render::Renderer renderer(cam, *w.ground);
  render::RadianceImage image;
  std::vector<render::Label> labels;
  renderer.render(w.scene_at(w.world->time_s()), mav, image, &labels);
  const render::Pose cam_pose = renderer.camera_pose(mav);
  const auto mask = render::test::outline_mask(
      renderer.width(), renderer.height(),
      render::test::opencv_project(cam.lens, cam_pose,
                                   render::test::circle_outline(top, w.look->disk_diameter_m / 2)));
  const auto c = render::test::compare_with_outline(labels, {render::Label::disk}, mask);
  EXPECT_GT(c.inside, 100) << "disk " << disk << " is in view";
  EXPECT_EQ(c.labelled_outside, 0) << "disk " << disk;
  EXPECT_EQ(c.inside_unlabelled, 0) << "disk " << disk;
}

TEST_F(TreasureHuntScene, PickingCameraSeesTheDisksWhereTheWorldHasThem) {
  const auto scenario =
      rig::scenario::Scenario::load(kSource / "models/scenarios/c3_treasure_hunt_1mav.yaml");
  rig::app::ScenarioBuilder builder(
      scenario, {.models_dir = kSource / "models", .out_dir = out_, .camera_scale = 0.5});
  auto w = builder.build_world();
  ASSERT_TRUE(w.treasure_hunt);
  auto radio = builder.build_radio(w);
  rig::app::SceneCache scenes([&](double t) { return w.scene_at(t); });
  bool late = false;
  auto mav = builder.build_mav(w, scenario.vehicles[0], scenes, late);
  ASSERT_TRUE(w.ground && w.look) << "the picking MAV's camera loads the treasure hunt's look";
  const auto cam = render::load_camera_config(kSource / "models/cameras/picking_colour.yaml", 0.5);
  w.world->step_until(2.0);  // the disks settle, the bases move
  const auto& layout = w.treasure_hunt->layout();
  expect_disk_where_opencv_projects_it(w, 0, cam);
  expect_disk_where_opencv_projects_it(w, layout.static_count, cam);  // on its base
  EXPECT_GT((w.treasure_hunt->base_p_world_m(0) - layout.bases[0].p_world_m(0.0)).norm(), 0.5);

  // Everything else of the arena is in the scene: the box's four walls (and the
  // bases' sides), the start zone's four painted sides, the layout's paint.
  const auto scene = w.scene_at(w.world->time_s());
  EXPECT_GE(scene.walls.size(), 4u + 4u * layout.bases.size());
  EXPECT_GE(w.ground->markings.size(), 8u + layout.paint.size());
  std::size_t disks = 0;
  for (const auto& p : scene.patches) disks += p.label == render::Label::disk;
  EXPECT_EQ(disks, w.treasure_hunt->disks().size());
}

TEST_F(TreasureHuntScene, ADiskHeldByTheGripperHangsUnderTheMagnetInThePickingCamera) {
  const auto scenario =
      rig::scenario::Scenario::load(kSource / "models/scenarios/c3_treasure_hunt_1mav.yaml");
  rig::app::ScenarioBuilder builder(
      scenario, {.models_dir = kSource / "models", .out_dir = out_, .camera_scale = 0.5});
  auto w = builder.build_world();
  auto radio = builder.build_radio(w);
  rig::app::SceneCache scenes([&](double t) { return w.scene_at(t); });
  bool late = false;
  auto mav = builder.build_mav(w, scenario.vehicles[0], scenes, late);
  // The MAV held 3 m up (kinematic), its gripper hanging free; a disk put 3 mm under
  // the magnet's face is pulled up and held once the magnet is on.
  dBodyID body = mav->body->ode_body();
  dBodySetKinematic(body);
  dBodySetPosition(body, -38.0, -23.0, 3.0);
  dBodySetLinearVel(body, 0, 0, 0);
  w.world->step_until(1.0);
  auto& gripper = mav->devices.payload->payload().gripper();
  const auto& disks = w.treasure_hunt->disks();
  const Eigen::Vector3d face = gripper.magnet_face_world_m();
  const double thickness = disks.body_params().thickness_m;
  dBodySetPosition(disks.ode_body(0), face.x(), face.y(), face.z() - 0.003 - thickness / 2);
  dBodySetLinearVel(disks.ode_body(0), 0, 0, 0);
  gripper.set_magnet(true);
  w.world->step_until(2.0);
  ASSERT_EQ(gripper.held_ode_body(), disks.ode_body(0));

  const auto cam = render::load_camera_config(kSource / "models/cameras/picking_colour.yaml", 0.5);
  render::Renderer renderer(cam, *w.ground);
  const auto state = mav->body->state();
  const render::Pose pose{state.p_world_m, state.q_world_body};
  const auto scene = w.scene_at(w.world->time_s());
  std::size_t disk_patches = 0;
  for (const auto& p : scene.patches) disk_patches += p.label == render::Label::disk;
  EXPECT_EQ(disk_patches, disks.size()) << "the held disk is drawn once";
  render::RadianceImage image;
  std::vector<render::Label> labels;
  renderer.render(scene, pose, image, &labels);
  const render::Pose cam_pose = renderer.camera_pose(pose);
  const Eigen::Vector3d magnet = gripper.magnet_face_world_m();
  const auto mask = render::test::outline_mask(
      renderer.width(), renderer.height(),
      render::test::opencv_project(
          cam.lens, cam_pose, render::test::circle_outline(magnet, w.look->disk_diameter_m / 2)));
  const auto disk = render::test::compare_with_outline(labels, {render::Label::disk}, mask);
  EXPECT_GT(disk.inside, 1000) << "large in view, a few decimetres under the lens";
  EXPECT_EQ(disk.labelled_outside, 0);
  const auto both = render::test::compare_with_outline(
      labels, {render::Label::disk, render::Label::gripper}, mask);
  EXPECT_EQ(both.inside_unlabelled, 0) << "the disk and the gripper on it fill the outline";
}

}  // namespace
