// World::cast_ray against independent geometry: the ground plane, boxes and a
// cylinder at known places give the distance, point and normal geometry says;
// the nearest of two geoms wins; a ray shorter than the gap finds nothing; the
// geoms of an ignored body are invisible.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "rig/world/world.hpp"
#include "test_support.hpp"

namespace rig::world {
namespace {

WorldParams params() {
  return WorldParams::load_default(test::models_dir());
}

// A static box (no body) centred at `p_world_m`.
GeomId add_static_box(World& w, const Eigen::Vector3d& size, const Eigen::Vector3d& p_world_m) {
  dGeomID g = dCreateBox(w.ode_space(), size.x(), size.y(), size.z());
  dGeomSetPosition(g, p_world_m.x(), p_world_m.y(), p_world_m.z());
  return w.add_geom(g, "box", w.add_material({"box", 0.5, false}), -1);
}

TEST(RayCast, StraightDownHitsTheGroundAtTheOriginHeight) {
  World w(params(), 1);
  const auto hit = w.cast_ray({1.0, -2.0, 3.25}, -Eigen::Vector3d::UnitZ(), 10.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->geom, w.ground_geom());
  EXPECT_NEAR(hit->distance_m, 3.25, 1e-12);
  EXPECT_NEAR((hit->p_world_m - Eigen::Vector3d(1.0, -2.0, 0.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((hit->n_world - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
  EXPECT_EQ(hit->body, nullptr);
}

TEST(RayCast, SlantedRayHitsTheGroundAtHeightOverCosine) {
  World w(params(), 1);
  for (const double theta : {0.1, 0.5, 1.0}) {
    const Eigen::Vector3d dir(std::sin(theta), 0.0, -std::cos(theta));
    const auto hit = w.cast_ray({0, 0, 2.0}, dir, 20.0);
    ASSERT_TRUE(hit) << theta;
    EXPECT_NEAR(hit->distance_m, 2.0 / std::cos(theta), 1e-9) << theta;
    EXPECT_NEAR(hit->p_world_m.x(), 2.0 * std::tan(theta), 1e-9) << theta;
  }
}

TEST(RayCast, ShorterThanTheGapFindsNothing) {
  World w(params(), 1);
  EXPECT_FALSE(w.cast_ray({0, 0, 3.0}, -Eigen::Vector3d::UnitZ(), 2.9));
  EXPECT_FALSE(w.cast_ray({0, 0, 3.0}, Eigen::Vector3d::UnitZ(), 100.0));  // up: open sky
}

TEST(RayCast, NearestOfTwoBoxesWinsWithItsFaceNormal) {
  World w(params(), 1);
  // Two boxes on the +x axis: near face of the first at x = 2.0, of the second at 4.5.
  const GeomId far_box = add_static_box(w, {1.0, 1.0, 1.0}, {5.0, 0.0, 1.0});
  const GeomId near_box = add_static_box(w, {0.4, 2.0, 2.0}, {2.2, 0.0, 1.0});
  const auto hit = w.cast_ray({0, 0, 1.0}, Eigen::Vector3d::UnitX(), 10.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->geom, near_box);
  EXPECT_NEAR(hit->distance_m, 2.0, 1e-9);
  EXPECT_NEAR((hit->n_world + Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-9);
  // Above the near box only the far one is in the way.
  const auto over = w.cast_ray({0, 0, 2.2}, Eigen::Vector3d::UnitX(), 10.0);
  EXPECT_FALSE(over);  // the far box top is at 1.5, the near one's at 2.0
  const auto mid = w.cast_ray({0, 0, 1.2}, Eigen::Vector3d::UnitX(), 10.0);
  ASSERT_TRUE(mid);
  EXPECT_EQ(mid->geom, near_box);
  const auto low = w.cast_ray({0, 3.0, 1.0}, Eigen::Vector3d::UnitX(), 10.0);
  EXPECT_FALSE(low);  // beside both boxes
  const auto beyond = w.cast_ray({3.0, 0, 1.0}, Eigen::Vector3d::UnitX(), 10.0);
  ASSERT_TRUE(beyond);  // starting past the near box
  EXPECT_EQ(beyond->geom, far_box);
  EXPECT_NEAR(beyond->distance_m, 1.5, 1e-9);
}

TEST(RayCast, LyingCylinderIsHitOnItsFlatTop) {
  World w(params(), 1);
  dGeomID g = dCreateCylinder(w.ode_space(), 0.1, 0.02);  // axis along z: a disk lying flat
  dGeomSetPosition(g, 3.0, 1.0, 0.01);
  const GeomId disk = w.add_geom(g, "disk", w.add_material({"steel", 0.5, true}), -1);
  const auto hit = w.cast_ray({3.05, 1.0, 2.0}, -Eigen::Vector3d::UnitZ(), 5.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->geom, disk);
  EXPECT_NEAR(hit->distance_m, 2.0 - 0.02, 1e-9);
  // Beside its rim the ray reaches the ground.
  const auto beside = w.cast_ray({3.15, 1.0, 2.0}, -Eigen::Vector3d::UnitZ(), 5.0);
  ASSERT_TRUE(beside);
  EXPECT_EQ(beside->geom, w.ground_geom());
}

TEST(RayCast, GeomsOfAnIgnoredBodyAreInvisible) {
  World w(params(), 1);
  dBodyID b = dBodyCreate(w.ode_world());
  dBodySetPosition(b, 0, 0, 2.0);
  dGeomID box = dCreateBox(w.ode_space(), 0.4, 0.4, 0.2);
  dGeomSetBody(box, b);
  const GeomId id = w.add_geom(box, "mav", w.add_material({"frame", 0.5, false}), -1);
  w.add_body(b, "mav");
  // From inside the box, ODE's ray reports the box; ignoring the body, the ground.
  const auto seen = w.cast_ray({0, 0, 2.0}, -Eigen::Vector3d::UnitZ(), 10.0);
  ASSERT_TRUE(seen);
  EXPECT_EQ(seen->geom, id);
  EXPECT_EQ(seen->body, b);
  const dBodyID ignore[] = {b};
  const auto through = w.cast_ray({0, 0, 2.0}, -Eigen::Vector3d::UnitZ(), 10.0, ignore);
  ASSERT_TRUE(through);
  EXPECT_EQ(through->geom, w.ground_geom());
  EXPECT_NEAR(through->distance_m, 2.0, 1e-12);
}

}  // namespace
}  // namespace rig::world
