// The renderer's faster paths give the bytes of its plain one: the AVX2 inner loops
// (where the CPU has AVX2) against the portable ones, and the sensor fused into the
// ray casting pass against render() followed by SensorSimulator::expose(). Scenes
// with the vehicle, disks, walls and another MAV, seen from poses that show paint,
// sand at every mip level, glints, the sky and the fisheye's dark corners.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "rig/render/renderer.hpp"
#include "rig/render/sensor_effects.hpp"
#include "test_support.hpp"

namespace rig::render {
namespace {

using test::kPoses;
using test::pose_of;
using test::ScenePose;
constexpr double kScale = 0.5;  // the resolution of the CI runs; every path still runs

class RenderPaths : public ::testing::TestWithParam<const char*> {
 protected:
  static void SetUpTestSuite() {
    ground_ = new GroundAppearance(
        load_ground_appearance(test::models_dir() / "render" / "arena_appearance.yaml"));
    pattern_ = new LandingPattern(
        load_landing_pattern(test::models_dir() / "arenas" / "landing_pattern.yaml"));
    scene_ = new Scene;
    add_landing_vehicle(*scene_, *pattern_, {26.0, -19.0}, 0.4);
    for (int i = 0; i < 8; ++i) {
      add_disk(*scene_, Eigen::Vector3d(20.0 + i, -16.0 + 0.5 * i, 0.01), 0.2, {0.8f, 0.1f, 0.1f});
    }
    add_drop_box(*scene_, {30, -22}, 0.1, 1.0, 0.3, {0.6f, 0.6f, 0.65f});
    add_mav(*scene_, Eigen::Vector3d(28, -17, 5), 0.65, {0.1f, 0.1f, 0.1f});
  }
  static void TearDownTestSuite() {
    delete scene_;
    delete pattern_;
    delete ground_;
  }
  CameraConfig camera() const { return load_camera_config(test::camera_file(GetParam()), kScale); }

  static GroundAppearance* ground_;
  static LandingPattern* pattern_;
  static Scene* scene_;
};
GroundAppearance* RenderPaths::ground_ = nullptr;
LandingPattern* RenderPaths::pattern_ = nullptr;
Scene* RenderPaths::scene_ = nullptr;

TEST_P(RenderPaths, BestKernelsGiveThePortableBytes) {
  const CameraConfig cam = camera();
  Renderer best(cam, *ground_), portable(cam, *ground_, Renderer::Kernels::portable);
  int glints = 0;
  for (const ScenePose& p : kPoses) {
    RadianceImage a, b;
    std::vector<Label> la, lb;
    const RenderStats sa = best.render(*scene_, pose_of(p), a, &la);
    const RenderStats sb = portable.render(*scene_, pose_of(p), b, &lb);
    EXPECT_EQ(a.data, b.data);
    EXPECT_EQ(la, lb);
    EXPECT_EQ(sa.glint_pixels, sb.glint_pixels);
    EXPECT_EQ(sa.primitive_tests, sb.primitive_tests);
    RadianceImage c;  // without labels the vector path stores no labels but the same radiance
    best.render(*scene_, pose_of(p), c);
    EXPECT_EQ(a.data, c.data);
    glints += sa.glint_pixels;
  }
  EXPECT_GT(glints, 0) << "no pose exercised the glint fallback";
}

TEST_P(RenderPaths, FusedSensorGivesTheBytesOfRenderThenExpose) {
  const CameraConfig cam = camera();
  Renderer renderer(cam, *ground_);
  SensorSimulator separate(cam, 5), fused(cam, 5);
  for (const ScenePose& p : kPoses) {
    separate.advance(0.025);
    fused.advance(0.025);
    RadianceImage radiance;
    Image a, b;
    FrameTruth ta, tb;
    const RenderStats sa = renderer.render(*scene_, pose_of(p), radiance);
    separate.expose(radiance, a, ta);
    const FrameExposure exposure =
        fused.begin_frame(renderer.width(), renderer.height(), renderer.channels(), b, tb);
    const RenderStats sb = renderer.render(*scene_, pose_of(p), exposure, b);
    EXPECT_EQ(a.data, b.data);
    EXPECT_EQ(a.format, b.format);
    EXPECT_EQ(a.stride, b.stride);
    EXPECT_EQ(ta.noise_offset, tb.noise_offset);
    EXPECT_EQ(ta.exposure_s, tb.exposure_s);
    EXPECT_EQ(sa.glint_pixels, sb.glint_pixels);
  }
}

// The fisheye's dark corners take a lookup of the 256 zero-radiance bytes: as a staircase
// of compares where the bytes climb one at a time (little noise), by shuffles otherwise.
TEST(RenderPathsDark, DarkCornersGiveTheBytesOfExposeAtAnyNoise) {
  const GroundAppearance ground =
      load_ground_appearance(test::models_dir() / "render" / "arena_appearance.yaml");
  for (const double read_noise_dn : {0.0, 1.5, 8.0, 40.0}) {
    for (const double black_level_dn : {0.0, 2.0, 30.0}) {
      CameraConfig cam = load_camera_config(test::camera_file("landing_bottom"), 0.25);
      cam.sensor.read_noise_dn = read_noise_dn;
      cam.sensor.black_level_dn = black_level_dn;
      Renderer renderer(cam, ground);
      SensorSimulator separate(cam, 3), fused(cam, 3);
      RadianceImage radiance;
      Image a, b;
      FrameTruth ta, tb;
      renderer.render(Scene{}, pose_of(kPoses[0]), radiance);
      separate.expose(radiance, a, ta);
      const FrameExposure exposure =
          fused.begin_frame(renderer.width(), renderer.height(), renderer.channels(), b, tb);
      renderer.render(Scene{}, pose_of(kPoses[0]), exposure, b);
      EXPECT_EQ(a.data, b.data) << "read noise " << read_noise_dn << " black " << black_level_dn;
    }
  }
}

TEST(RenderPathsSize, FusedRenderRejectsAFrameBegunForAnotherSize) {
  const GroundAppearance ground =
      load_ground_appearance(test::models_dir() / "render" / "arena_appearance.yaml");
  const CameraConfig cam = load_camera_config(test::camera_file("landing_front"), 0.25);
  Renderer renderer(cam, ground);
  SensorSimulator sensor(cam, 1);
  Image image;
  FrameTruth truth;
  const FrameExposure exposure =
      sensor.begin_frame(renderer.width() / 2, renderer.height(), 1, image, truth);
  EXPECT_THROW(renderer.render(Scene{}, Pose{}, exposure, image), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(AllCameras, RenderPaths, ::testing::ValuesIn(test::kCameraNames));

}  // namespace
}  // namespace rig::render
