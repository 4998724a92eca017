// Shadows of the MAVs (ShadowCaster): the shadow on the ground is where OpenCV projects
// the caster's disk moved along the sun onto z = 0; what lies in it is lit by the sky
// alone (sand, paint, disks, walls), glints there go out, nothing outside changes; and
// the AVX2 paths, the portable ones and the fused sensor still give the same bytes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "outline_truth.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/sensor_effects.hpp"
#include "test_support.hpp"

namespace rig::render {
namespace {

using test::circle_outline;
using test::compare_with_outline;
using test::opencv_project;
using test::outline_mask;
using test::radiance_of;

constexpr double kScale = 0.5;
const Eigen::Vector3d kCaster_m(1.0, 0.5, 6.0);  // a MAV above the camera's
constexpr double kMavDiameter_m = 0.65;

GroundAppearance plain_ground() {
  GroundAppearance g;
  g.sand_model.tile_texels = 256;
  g.sand_model.glint_fraction = 0.02;  // plenty of facets for the glint checks
  build_ground_appearance(g);
  return g;
}

Pose camera_mav() {
  return test::pose_of({0.0, 0.0, 4.0, 0.3, 0.05, -0.04});
}

// Where the test expects the shadow's centre at height z: the caster moved along the sun.
Eigen::Vector3d shadow_centre(const Lighting& light, const Eigen::Vector3d& caster, double z) {
  const Eigen::Vector3d sun = light.sun_direction_world.normalized();
  const Eigen::Vector2d c = caster.head<2>() - (caster.z() - z) / sun.z() * sun.head<2>();
  return {c.x(), c.y(), z};
}

float horizontal_light(const Lighting& l) {
  return static_cast<float>(l.ambient + l.sun * l.sun_direction_world.normalized().z());
}

TEST(Shadow, OnTheGroundWhereOpenCvProjectsTheCastersDiskAlongTheSun) {
  const GroundAppearance ground = plain_ground();
  const CameraConfig cam = load_camera_config(test::camera_file("picking_colour"), kScale);
  Renderer renderer(cam, ground);
  Scene scene;
  add_mav_shadow(scene, kCaster_m, kMavDiameter_m);
  RadianceImage image;
  std::vector<Label> labels;
  renderer.render(scene, camera_mav(), image, &labels);

  const Eigen::Vector3d centre = shadow_centre(ground.lighting, kCaster_m, 0.0);
  const auto on_ground = shadow_on_ground(ground.lighting, kCaster_m);
  ASSERT_TRUE(on_ground.has_value());
  EXPECT_LT((*on_ground - centre.head<2>()).norm(), 1e-12);
  const auto outline = opencv_project(cam.lens, renderer.camera_pose(camera_mav()),
                                      circle_outline(centre, kMavDiameter_m / 2));
  const auto c = compare_with_outline(labels, {Label::shadow},
                                      outline_mask(renderer.width(), renderer.height(), outline));
  EXPECT_GT(c.inside, 3000) << "the shadow must be well in view";
  EXPECT_EQ(c.labelled_outside, 0);
  EXPECT_EQ(c.inside_unlabelled, 0);
  EXPECT_NEAR(c.labelled, c.inside, 0.05 * c.inside);  // fillPoly fills the edge pixels too
}

TEST(Shadow, GroundInItIsLitByTheSkyAloneAndNothingElseChanges) {
  const GroundAppearance ground = plain_ground();
  const CameraConfig cam = load_camera_config(test::camera_file("picking_colour"), kScale);
  Renderer renderer(cam, ground);
  Scene lit_scene, scene;
  add_mav_shadow(scene, kCaster_m, kMavDiameter_m);
  RadianceImage lit, shaded;
  std::vector<Label> lit_labels, labels;
  const RenderStats lit_stats = renderer.render(lit_scene, camera_mav(), lit, &lit_labels);
  const RenderStats stats = renderer.render(scene, camera_mav(), shaded, &labels);

  // Sand texels turn into radiance by (byte * scale) >> 8: the shadow's scale over the
  // lit one, to within the quantisation of both.
  const float ratio =
      static_cast<float>(ground.lighting.ambient) / horizontal_light(ground.lighting);
  int in_shadow = 0, off = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != Label::shadow) {
      EXPECT_EQ(labels[i], lit_labels[i]) << i;
      for (int ch = 0; ch < 3; ++ch) ASSERT_EQ(shaded.data[3 * i + ch], lit.data[3 * i + ch]) << i;
      continue;
    }
    ASSERT_EQ(lit_labels[i], Label::ground) << i;
    ++in_shadow;
    for (int ch = 0; ch < 3; ++ch) {
      const float expected = lit.data[3 * i + ch] * ratio;
      if (std::abs(shaded.data[3 * i + ch] - expected) > 0.02f * expected + 20.f) {
        ++off;  // a glint that went out
        break;
      }
    }
  }
  EXPECT_GT(in_shadow, 3000);
  const int glints_gone = lit_stats.glint_pixels - stats.glint_pixels;
  EXPECT_GE(glints_gone, 0);
  EXPECT_EQ(off, glints_gone) << "only the glints in the shadow differ from the sky-lit sand";
}

TEST(Shadow, ObjectsInItAreLitByTheSkyAloneAndKeepTheirLabels) {
  const GroundAppearance ground = plain_ground();
  const CameraConfig cam = load_camera_config(test::camera_file("picking_colour"), kScale);
  Renderer renderer(cam, ground);
  const Lighting& light = ground.lighting;
  constexpr double kDiskTop_m = 0.02;
  const Eigen::Vector3d centre = shadow_centre(light, kCaster_m, kDiskTop_m);
  const Colour red{0.8f, 0.1f, 0.1f}, blue{0.05f, 0.12f, 0.7f};
  Scene scene;
  add_mav_shadow(scene, kCaster_m, kMavDiameter_m);
  add_disk(scene, centre, 0.2, red);  // wholly in the shadow
  // Half in it: on the shadow's edge.
  const Eigen::Vector3d edge = centre + Eigen::Vector3d(kMavDiameter_m / 2, 0.0, 0.0);
  add_disk(scene, edge, 0.2, blue);
  RadianceImage image;
  std::vector<Label> labels;
  renderer.render(scene, camera_mav(), image, &labels);

  const float ambient = static_cast<float>(light.ambient), full = horizontal_light(light);
  const Pose cam_pose = renderer.camera_pose(camera_mav());
  const auto shadow_at_disks =
      outline_mask(renderer.width(), renderer.height(),
                   opencv_project(cam.lens, cam_pose, circle_outline(centre, kMavDiameter_m / 2)));
  int red_pixels = 0, blue_lit = 0, blue_dark = 0, blue_wrong = 0;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != Label::disk) continue;
    const std::uint16_t* px = &image.data[3 * i];
    const int u = static_cast<int>(i % renderer.width()),
              v = static_cast<int>(i / renderer.width());
    if (px[2] < px[0]) {  // red
      ++red_pixels;
      for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(px[ch], radiance_of(red[ch] * ambient)) << i;
      continue;
    }
    const bool dark = px[2] == radiance_of(blue[2] * ambient);
    const bool bright = px[2] == radiance_of(blue[2] * full);
    ASSERT_TRUE(dark || bright) << "a blue disk pixel is lit or in the shadow: " << px[2];
    (dark ? blue_dark : blue_lit)++;
    // Where OpenCV puts the shadow at the disks' height (off its border band).
    if (shadow_at_disks.border.at<std::uint8_t>(v, u) == 0 &&
        dark != (shadow_at_disks.inside.at<std::uint8_t>(v, u) != 0)) {
      ++blue_wrong;
    }
  }
  EXPECT_GT(red_pixels, 100);
  EXPECT_GT(blue_lit, 30);
  EXPECT_GT(blue_dark, 30);
  EXPECT_EQ(blue_wrong, 0);
}

TEST(Shadow, PaintInItIsLitByTheSkyAlone) {
  GroundAppearance ground = plain_ground();
  const Eigen::Vector3d centre = shadow_centre(ground.lighting, kCaster_m, 0.0);
  Marking line;
  line.a_world_m = centre.head<2>() - Eigen::Vector2d(2.0, 0.0);
  line.b_world_m = centre.head<2>() + Eigen::Vector2d(2.0, 0.0);
  line.width_m = 0.1;
  line.colour = {0.95f, 0.95f, 0.95f};
  ground.markings = {line};
  build_ground_appearance(ground);
  for (const char* name : test::kCameraNames) {
    const CameraConfig cam = load_camera_config(test::camera_file(name), kScale);
    Renderer renderer(cam, ground);
    Scene scene;
    add_mav_shadow(scene, kCaster_m, kMavDiameter_m);
    RadianceImage image;
    std::vector<Label> labels;
    // Each camera looks at the line's shadowed part from over the caster's shadow.
    Pose mav = camera_mav();
    if (std::string(name) != "picking_colour") {
      mav = test::pose_of({centre.x() - 3.0, centre.y(), 3.0, 0.0, 0.35, 0.0});
    }
    renderer.render(scene, mav, image, &labels);
    const float paint = luminance(line.colour);
    const std::uint16_t dark = radiance_of((renderer.channels() == 3 ? line.colour.x() : paint) *
                                           static_cast<float>(ground.lighting.ambient));
    int dark_paint = 0, lit_paint = 0;
    for (std::size_t i = 0; i < labels.size(); ++i) {
      const std::uint16_t value = image.data[i * renderer.channels()];
      if (labels[i] == Label::shadow && value == dark) ++dark_paint;
      if (labels[i] == Label::marking) ++lit_paint;
    }
    EXPECT_GT(dark_paint, 20) << name;
    EXPECT_GT(lit_paint, 20) << name << ": the line runs on out of the shadow";
  }
}

TEST(Shadow, NoneWithTheSunBelowTheHorizon) {
  GroundAppearance ground = plain_ground();
  ground.lighting.sun_direction_world = {0.5, 0.0, -0.2};
  const CameraConfig cam = load_camera_config(test::camera_file("picking_colour"), 0.25);
  Renderer renderer(cam, ground);
  Scene scene;
  add_mav_shadow(scene, kCaster_m, kMavDiameter_m);
  RadianceImage a, b;
  std::vector<Label> la, lb;
  renderer.render(scene, camera_mav(), a, &la);
  renderer.render(Scene{}, camera_mav(), b, &lb);
  EXPECT_EQ(a.data, b.data);
  EXPECT_EQ(la, lb);
  EXPECT_FALSE(shadow_on_ground(ground.lighting, kCaster_m).has_value());
}

// Scenes with shadows take other paths through the inner loops (the unobstructed tiles of
// a mono camera go through the rows with primitives): still the same bytes everywhere.
class ShadowPaths : public ::testing::TestWithParam<const char*> {};

TEST_P(ShadowPaths, BestKernelsAndFusedSensorGiveThePortableBytes) {
  const GroundAppearance ground =
      load_ground_appearance(test::models_dir() / "render" / "arena_appearance.yaml");
  const CameraConfig cam = load_camera_config(test::camera_file(GetParam()), kScale);
  Renderer best(cam, ground), portable(cam, ground, Renderer::Kernels::portable);
  // Over the painted centre line x = 0 and a tangent of the figure eight, with disks, a
  // base, a drop box wall and another MAV in and out of the shadows.
  Scene scene;
  const Eigen::Vector3d other(0.5, 1.0, 5.0), own(-0.5, -1.0, 4.0);
  add_mav(scene, other, kMavDiameter_m, {0.1f, 0.1f, 0.1f});
  add_mav_shadow(scene, other, kMavDiameter_m);
  add_mav_shadow(scene, own, kMavDiameter_m);
  for (int i = 0; i < 6; ++i) {
    add_disk(scene, Eigen::Vector3d(-2.0 + 0.4 * i, -1.6 + 0.3 * i, 0.02), 0.2, {0.8f, 0.1f, 0.1f});
  }
  add_disk_on_base(scene, {-1.0, -1.8, 0.0}, 0.6, 0.2, 0.2, {0.9f, 0.78f, 0.05f},
                   {0.12f, 0.12f, 0.12f}, 0.3);
  add_drop_box(scene, {-2.3, -1.0}, 0.2, 1.0, 1.0, 0.3, {0.6f, 0.6f, 0.65f}, {0.3f, 0.3f, 0.3f});
  GripperLook gripper;
  const Pose poses[] = {test::pose_of({-0.5, -1.0, 4.0, 0.4, 0.06, 0.03}),
                        test::pose_of({-3.5, -1.0, 2.5, 0.1, 0.4, 0.0}),
                        test::pose_of({-0.5, -1.0, 8.0, 2.0, -0.1, 0.1})};
  SensorSimulator separate(cam, 5), fused(cam, 5);
  int shadow_pixels = 0;
  for (const Pose& pose : poses) {
    Scene held = scene;  // the own MAV carries a disk
    add_held_disk(held, pose, kDefaultMagnetBody_m, 0.2, {0.06f, 0.55f, 0.1f}, &gripper);
    RadianceImage a, b, c;
    std::vector<Label> la, lb;
    const RenderStats sa = best.render(held, pose, a, &la);
    const RenderStats sb = portable.render(held, pose, b, &lb);
    EXPECT_EQ(a.data, b.data);
    EXPECT_EQ(la, lb);
    EXPECT_EQ(sa.glint_pixels, sb.glint_pixels);
    EXPECT_EQ(sa.primitive_tests, sb.primitive_tests);
    best.render(held, pose, c);
    EXPECT_EQ(a.data, c.data) << "without labels";
    separate.advance(0.025);
    fused.advance(0.025);
    Image ia, ib;
    FrameTruth ta, tb;
    separate.expose(a, ia, ta);
    const FrameExposure exposure =
        fused.begin_frame(best.width(), best.height(), best.channels(), ib, tb);
    best.render(held, pose, exposure, ib);
    EXPECT_EQ(ia.data, ib.data) << "fused sensor";
    shadow_pixels += static_cast<int>(std::count(la.begin(), la.end(), Label::shadow));
  }
  EXPECT_GT(shadow_pixels, 1000) << "the poses must show shadows";
}

INSTANTIATE_TEST_SUITE_P(AllCameras, ShadowPaths, ::testing::ValuesIn(test::kCameraNames));

}  // namespace
}  // namespace rig::render
