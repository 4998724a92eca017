// Arena appearance: painted markings land where the file puts them, the
// landing pattern's black parts follow its dimensions, the sand texture is
// seeded, and sun glints appear only where a facet can mirror the sun.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rig/render/renderer.hpp"
#include "test_support.hpp"

namespace rig::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(MarkingMap, PaintsSegmentsArcsAndRectanglesWhereTheyAre) {
  Marking line;
  line.a_world_m = {-10, 2};
  line.b_world_m = {10, 2};
  line.width_m = 0.2;
  Marking arc;
  arc.kind = Marking::Kind::arc;
  arc.a_world_m = {0, 0};
  arc.radius_m = 5;
  arc.start_rad = 0;
  arc.end_rad = std::numbers::pi / 2;
  arc.width_m = 0.1;
  arc.colour = {0.9, 0.1, 0.1};
  const MarkingMap map({line, arc}, 0.02);
  EXPECT_NE(map.index_at(3.0f, 2.05f), 0);
  EXPECT_EQ(map.index_at(3.0f, 2.15f), 0);
  EXPECT_EQ(map.index_at(3.0f, 1.85f), 0);
  EXPECT_NE(map.index_at(5.0f * std::cos(0.7f), 5.0f * std::sin(0.7f)), 0);
  EXPECT_EQ(map.index_at(5.0f * std::cos(2.0f), 5.0f * std::sin(2.0f)), 0)
      << "outside the arc's angle";
  EXPECT_EQ(map.index_at(0.0f, 0.0f), 0);
  EXPECT_EQ(map.palette().size(), 3u);
  EXPECT_NE(map.index_at(3.0f, 2.0f), map.index_at(5.0f * std::cos(0.7f), 5.0f * std::sin(0.7f)));
}

TEST(Appearance, ArenaFileLoadsAndPaintsTheTrack) {
  const auto a = load_ground_appearance(test::models_dir() / "render" / "arena_appearance.yaml");
  // The right circle of the figure eight passes through (47.5, 0).
  EXPECT_NE(a.marking_map.index_at(47.5f, 0.0f), 0);
  EXPECT_EQ(a.marking_map.index_at(47.0f, 0.0f), 0);
  EXPECT_NE(a.marking_map.index_at(0.0f, 0.0f), 0)
      << "the crossing of the tangents and the centre line";
  EXPECT_EQ(a.marking_map.index_at(10.0f, 5.0f), 0);
  EXPECT_GT(a.marking_map.painted_tiles(), 0u);
}

TEST(LandingPattern, BlackWhereTheCrossedCircleIs) {
  const auto p = load_landing_pattern(test::models_dir() / "arenas" / "landing_pattern.yaml");
  EXPECT_DOUBLE_EQ(p.platform_height_m, 1.7);
  const double r = p.outer_diameter_m / 2;
  EXPECT_TRUE(p.is_black(r - 0.01, 0.3 * 0));
  EXPECT_TRUE(p.is_black(0.0, r - p.line_width_m / 2));
  EXPECT_FALSE(p.is_black(r + 0.01, 0.0));
  EXPECT_FALSE(p.is_black(r - p.line_width_m - 0.01, 0.1)) << "white between ring and cross";
  EXPECT_TRUE(p.is_black(0.3, 0.02)) << "cross bar along x";
  EXPECT_TRUE(p.is_black(-0.02, -0.4)) << "cross bar along y";
  EXPECT_FALSE(p.is_black(0.3, 0.3));
  EXPECT_FALSE(p.is_black(0.7, 0.7)) << "corner of the platform";
}

TEST(SandTexture, SeededAndNearItsAlbedo) {
  SandModel m;
  m.tile_texels = 256;
  const auto a = SandTexture::generate(m), b = SandTexture::generate(m);
  m.seed = 2;
  const auto c = SandTexture::generate(m);
  EXPECT_EQ(a.mono[0], b.mono[0]);
  EXPECT_NE(a.mono[0], c.mono[0]);
  double sum = 0;
  for (auto v : a.mono[0]) sum += v & 0xFE;
  EXPECT_NEAR(sum / a.mono[0].size() / 255.0, luminance(m.albedo), 0.03);
  EXPECT_EQ(a.levels, 6);  // 256 down to 8
}

TEST(Glints, AppearOnlyNearTheSunsMirrorDirection) {
  auto cam = load_camera_config(test::camera_file("landing_bottom"), 0.5);
  GroundAppearance ground;
  ground.sand_model.tile_texels = 256;
  ground.sand_model.glint_fraction = 0.1;
  ground.lighting.sun_direction_world =
      Eigen::Vector3d(std::cos(50 * kDeg), 0, std::sin(50 * kDeg));
  build_ground_appearance(ground);
  GroundAppearance matte = ground;
  matte.sand_model.glint_fraction = 0;
  build_ground_appearance(matte);
  Renderer shiny(cam, ground), dull(cam, matte);
  Pose mav;
  mav.p_world_m = {0, 0, 10};
  RadianceImage a, b;
  const Scene scene;
  const auto stats = shiny.render(scene, mav, a);
  EXPECT_EQ(dull.render(scene, mav, b).glint_pixels, 0);
  ASSERT_GT(stats.glint_pixels, 20);
  // Mirror direction: the ray whose reflection about the ground's normal is the sun.
  const Eigen::Vector3d s = ground.lighting.sun_direction_world;
  const Eigen::Vector3d mirror(s.x(), s.y(), -s.z());
  const double max_angle =
      2 * (ground.sand_model.glint_tilt_deg + ground.sand_model.glint_cone_deg) * kDeg;
  const Pose cp = shiny.camera_pose(mav);
  int differing = 0;
  for (int v = 0; v < a.height; ++v) {
    for (int u = 0; u < a.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * a.width + u;
      if (a.data[i] == b.data[i]) continue;
      ++differing;
      const Eigen::Vector3d ray = cp.q_world_body * *cam.lens.unproject({double(u), double(v)});
      EXPECT_LE(std::acos(std::clamp(ray.dot(mirror), -1.0, 1.0)), max_angle + 0.02);
    }
  }
  EXPECT_EQ(differing, stats.glint_pixels);
}

}  // namespace
}  // namespace rig::render
