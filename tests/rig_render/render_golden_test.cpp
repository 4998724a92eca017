// The renderer's bytes are pinned: hashes of the radiance, the labels and the fused
// 8-bit frames of each camera over poses that show paint, sand at every mip level,
// glints, the sky, the raised primitives and the fisheye's dark corners. A speed-up
// that changes any pixel fails here; if a change of pixels is intended, say why in
// docs/rendering.md and the commit and update the hashes (the failure prints them).
// render_paths_test.cpp checks the paths against each other, this checks them against
// what they gave before.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <string>

#include "rig/render/renderer.hpp"
#include "rig/render/sensor_effects.hpp"
#include "test_support.hpp"
#include "test_support/byte_hash.hpp"

namespace rig::render {
namespace {

using test::kPoses;
using test::pose_of;

// Hashes everything the renderer gives for `camera` at `scale` over `poses`.
std::uint64_t render_hash(const char* camera, double scale, int poses) {
  const GroundAppearance ground =
      load_ground_appearance(test::models_dir() / "render" / "arena_appearance.yaml");
  const LandingPattern pattern =
      load_landing_pattern(test::models_dir() / "arenas" / "landing_pattern.yaml");
  Scene scene;
  add_landing_vehicle(scene, pattern, {26.0, -19.0}, 0.4);
  for (int i = 0; i < 8; ++i) {
    add_disk(scene, Eigen::Vector3d(20.0 + i, -16.0 + 0.5 * i, 0.01), 0.2, {0.8f, 0.1f, 0.1f});
  }
  add_flat_object(scene, Eigen::Vector3d(24, -14, 0.1), 0.3, 2.0, 0.2, {0.95f, 0.45f, 0.05f});
  add_drop_box(scene, {30, -22}, 0.1, 1.0, 0.3, {0.6f, 0.6f, 0.65f});
  add_mav(scene, Eigen::Vector3d(28, -17, 5), 0.65, {0.1f, 0.1f, 0.1f});
  const CameraConfig cam = load_camera_config(test::camera_file(camera), scale);
  Renderer renderer(cam, ground);
  SensorSimulator sensor(cam, 7);
  test_support::ByteHash hash;
  for (int i = 0; i < poses; ++i) {
    const Pose pose = pose_of(kPoses[i]);
    RadianceImage radiance;
    std::vector<Label> labels;
    const RenderStats stats = renderer.render(scene, pose, radiance, &labels);
    hash.add(radiance.data.data(), radiance.data.size() * sizeof radiance.data[0]);
    hash.add(labels.data(), labels.size() * sizeof labels[0]);
    hash.add(&stats.glint_pixels, sizeof stats.glint_pixels);
    RadianceImage plain;  // without labels the renderer may take other paths: same bytes
    renderer.render(scene, pose, plain);
    EXPECT_EQ(plain.data, radiance.data) << camera << " pose " << i;
    sensor.advance(0.025);
    Image image;
    FrameTruth truth;
    const FrameExposure exposure =
        sensor.begin_frame(renderer.width(), renderer.height(), renderer.channels(), image, truth);
    renderer.render(scene, pose, exposure, image);
    hash.add(image.data.data(), image.data.size());
  }
  return hash.value;
}

struct Golden {
  const char* camera;
  double scale;
  int poses;
  std::uint64_t hash;
};

class RenderGolden : public ::testing::TestWithParam<Golden> {};

TEST_P(RenderGolden, BytesAreThoseOfTheReference) {
  const Golden& g = GetParam();
  const std::uint64_t h = render_hash(g.camera, g.scale, g.poses);
  EXPECT_EQ(h, g.hash) << g.camera << " at scale " << g.scale << ": got 0x" << std::hex << h;
}

// Full resolution (the tiles as the rig uses them) for the bench's first pose, half
// resolution (as CI runs) for all poses.
INSTANTIATE_TEST_SUITE_P(AllCameras, RenderGolden,
                         ::testing::Values(Golden{"landing_bottom", 1.0, 1, 0xa4bc4c92dee718ffULL},
                                           Golden{"landing_front", 1.0, 1, 0xcc00bd782839f93fULL},
                                           Golden{"picking_colour", 1.0, 1, 0xd48632b4a082bb79ULL},
                                           Golden{"landing_bottom", 0.5, 6, 0xf7e0b42279a94060ULL},
                                           Golden{"landing_front", 0.5, 6, 0x19ed3584efe57891ULL},
                                           Golden{"picking_colour", 0.5, 6, 0x102903314a893f21ULL}),
                         [](const ::testing::TestParamInfo<Golden>& p) {
                           return std::string(p.param.camera) +
                                  (p.param.scale == 1.0 ? "_full" : "_half");
                         });

}  // namespace
}  // namespace rig::render
