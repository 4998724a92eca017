// The treasure-hunt arenas: six layouts from their seeds, each with the paper's
// objects (13 static disks of the four colours, 3 yellow on moving bases) inside
// the field, clear of both zones and spaced as the file says, the box inside its
// zone; the same number gives the same layout. Physics: a moving base keeps its
// speed on its circle and carries its disk; a disk released over the drop box
// lands inside it, one released beside it does not.
#include "rig/world/treasure_hunt_arena.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <map>
#include <set>

#include "test_support.hpp"

namespace rig::world {
namespace {

TreasureHuntArenaParams params() {
  return TreasureHuntArenaParams::load_named(test::models_dir(), "c3_treasure_hunt");
}

ArenaParams arena() {
  return ArenaParams::load_named(test::models_dir(), "mbzirc2017");
}

TEST(TreasureHuntLayout, SixLayoutsHoldThePapersObjectsInsideTheRules) {
  const auto p = params();
  const auto a = arena();
  ASSERT_EQ(p.layout_seeds.size(), 6u);
  std::set<std::pair<long, long>> first_disks;
  for (int n = 1; n <= 6; ++n) {
    const TreasureHuntLayout l = generate_layout(p, a, n);
    ASSERT_EQ(l.disks.size(), 16u);
    EXPECT_EQ(l.static_count, 13u);
    ASSERT_EQ(l.bases.size(), 3u);
    std::map<std::string, int> colours;
    for (std::size_t i = 0; i < l.static_count; ++i) ++colours[l.disks[i].colour];
    EXPECT_EQ(colours["red"] + colours["green"] + colours["blue"] + colours["yellow"], 13);
    for (std::size_t i = l.static_count; i < l.disks.size(); ++i)
      EXPECT_EQ(l.disks[i].colour, "yellow");
    // Every object's footprint inside the field's margin and clear of the zones.
    std::vector<std::pair<Eigen::Vector2d, double>> objects;
    for (std::size_t i = 0; i < l.static_count; ++i)
      objects.emplace_back(l.disks[i].p_world_m.head<2>(), 0.5 * p.disk.diameter_m);
    for (const auto& b : l.bases)
      objects.emplace_back(b.centre_world_m, b.radius_m + 0.5 * std::sqrt(2.0) * p.base.size_m);
    for (const auto& o : l.orange)
      objects.emplace_back(o.centre_world_m, 0.5 * p.orange_size_m.x());
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const auto& [c, r] = objects[i];
      EXPECT_LE(std::abs(c.x()) + r, 0.5 * a.length_x_m - p.field_margin_m + 1e-9);
      EXPECT_LE(std::abs(c.y()) + r, 0.5 * a.width_y_m - p.field_margin_m + 1e-9);
      // The distance from a square zone to a point beyond its edge is at least the
      // larger coordinate offset minus the half side.
      for (const SquareZone& z : {l.start_zone, l.drop_zone}) {
        const Eigen::Vector2d d = (c - z.centre_world_m).cwiseAbs();
        EXPECT_GE(d.maxCoeff() - 0.5 * z.size_m, p.zone_clearance_m + r - 1e-9);
      }
      for (std::size_t j = i + 1; j < objects.size(); ++j)
        EXPECT_GE((c - objects[j].first).norm(), r + objects[j].second + p.min_spacing_m - 1e-9);
    }
    // The box's four corners in the drop zone.
    for (int sx : {-1, 1}) {
      for (int sy : {-1, 1}) {
        const Eigen::Vector2d corner =
            l.box_centre_world_m +
            Eigen::Rotation2Dd(l.box_yaw_rad) *
                Eigen::Vector2d(sx * 0.5 * p.box.size_x_m, sy * 0.5 * p.box.size_y_m);
        EXPECT_TRUE(l.drop_zone.contains(corner)) << "layout " << n;
      }
    }
    EXPECT_EQ(static_cast<int>(l.paint.size()), p.markings);
    first_disks.insert(
        {std::lround(l.disks[0].p_world_m.x() * 1e3), std::lround(l.disks[0].p_world_m.y() * 1e3)});
  }
  EXPECT_EQ(first_disks.size(), 6u) << "six different arenas";
}

TEST(TreasureHuntLayout, SameNumberSameLayoutAndSeedsCycleThroughTheSix) {
  const auto p = params();
  const auto a = arena();
  const auto l1 = generate_layout(p, a, 3);
  const auto l2 = generate_layout(p, a, 3);
  for (std::size_t i = 0; i < l1.disks.size(); ++i)
    EXPECT_EQ(l1.disks[i].p_world_m, l2.disks[i].p_world_m);
  EXPECT_EQ(layout_for_seed(p, 1), 1);
  EXPECT_EQ(layout_for_seed(p, 6), 6);
  EXPECT_EQ(layout_for_seed(p, 7), 1);
  EXPECT_EQ(layout_for_seed(p, 0), 6);
  EXPECT_THROW(generate_layout(p, a, 7), std::out_of_range);
}

TEST(TreasureHuntArena, MovingBaseKeepsItsSpeedOnItsCircleAndCarriesItsDisk) {
  const auto p = params();
  const auto l = generate_layout(p, arena(), 1);
  World w(WorldParams::load_default(test::models_dir()), 1);
  TreasureHuntArena hunt(w, p, l);
  const double t_end = 20.0;
  Eigen::Vector2d last = hunt.base_p_world_m(0);
  double path_m = 0;
  while (w.time_s() < t_end) {
    w.step();
    const Eigen::Vector2d now = hunt.base_p_world_m(0);
    path_m += (now - last).norm();
    last = now;
  }
  EXPECT_NEAR(path_m / t_end, p.base.speed_m_s, 0.01 * p.base.speed_m_s);
  EXPECT_NEAR((last - l.bases[0].centre_world_m).norm(), p.base.circle_radius_m, 1e-3);
  EXPECT_LE(p.base.speed_m_s, 5.0 / 3.6);  // the rules' 5 km/h
  for (std::size_t k = 0; k < l.bases.size(); ++k) {
    const std::size_t disk = l.static_count + k;
    EXPECT_EQ(hunt.base_of_disk(disk), k);
    const dReal* d = dBodyGetPosition(hunt.disks().ode_body(disk));
    // Still on the base: centred within a few centimetres, at the base's top.
    EXPECT_LT((Eigen::Vector2d(d[0], d[1]) - hunt.base_p_world_m(k)).norm(), 0.05);
    EXPECT_NEAR(d[2], p.base.height_m + 0.5 * p.disk.thickness_m, 2e-3);
  }
}

// Released a metre above the box's centre (with a little sideways speed, as from a
// MAV hovering in wind), the disk lands inside the walls; released half a metre
// outside the wall, it does not.
TEST(TreasureHuntArena, DiskReleasedOverTheBoxLandsInside) {
  const auto p = params();
  const auto l = generate_layout(p, arena(), 2);
  World w(WorldParams::load_default(test::models_dir()), 1);
  TreasureHuntArena hunt(w, p, l);
  const Eigen::Vector2d c = l.box_centre_world_m;
  const Eigen::Vector2d outside =
      c + Eigen::Rotation2Dd(l.box_yaw_rad) * Eigen::Vector2d(0.5 * p.box.size_x_m + 0.5, 0);
  dBodyID in = hunt.disks().ode_body(0), out = hunt.disks().ode_body(1);
  dBodySetPosition(in, c.x(), c.y(), 1.0);
  dBodySetLinearVel(in, 0.3, -0.2, 0);
  dBodySetPosition(out, outside.x(), outside.y(), 1.0);
  w.step_until(3.0);
  const dReal* a = dBodyGetPosition(in);
  const dReal* b = dBodyGetPosition(out);
  EXPECT_TRUE(hunt.in_box({a[0], a[1], a[2]}));
  EXPECT_LT(a[2], 0.5 * p.disk.thickness_m + 0.005);  // on the floor, not on a wall
  EXPECT_FALSE(hunt.in_box({b[0], b[1], b[2]}));
  EXPECT_TRUE(l.drop_zone.contains({b[0], b[1]}));
}

}  // namespace
}  // namespace rig::world
