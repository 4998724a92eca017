// The LIDAR-Lite v3 on a Matrice 100 against independent geometry: level at
// height h over the ground it sees h minus the mount's depth below the centre of
// mass, rolled by theta (h - d cos theta)/cos theta, over the landing platform the
// distance to the platform top, beyond its range no return; the MAV's own geoms
// never block the beam; the actor samples at its rate and feeds the error model.
#include "rig/payload/lidar_rangefinder.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "payload_fixture.hpp"
#include "rig/world/landing_vehicle.hpp"

namespace rig::payload {
namespace {

using test::hold_pose;

LidarMount mount() {
  return LidarMount::load(test::load_model("vehicles/picking_payload.yaml").child("lidar"));
}
sensors::LidarLiteParams lidar_params() {
  return sensors::LidarLiteParams::load(test::load_model("sensors/lidar_lite_v3.yaml"));
}

struct Rig {
  world::World world{test::physics(), 3};
  vehicle::Matrice100 mav{world, test::matrice100(), "mav", {0, 0, 1.0}, 0.0};
};

TEST(LidarMount, FileMountPointsDownBelowTheCentreOfMass) {
  const LidarMount m = mount();
  EXPECT_LT(m.p_body_m.z(), 0.0);
  EXPECT_NEAR(m.dir_body.norm(), 1.0, 1e-12);
  EXPECT_GT(-m.dir_body.z(), 0.99);
}

TEST(LidarRangeFinder, LevelOverGroundSeesHeightMinusMountDepth) {
  Rig r;
  const LidarMount m = mount();
  ASSERT_NEAR(m.dir_body.z(), -1.0, 1e-12);
  for (const double h : {0.8, 3.0, 12.5}) {
    hold_pose(r.mav.ode_body(), {2.0, -1.0, h});
    const auto hit = cast_mounted_beam(r.world, r.mav.ode_body(), m, 40.0);
    ASSERT_TRUE(hit) << h;
    EXPECT_EQ(hit->geom, r.world.ground_geom()) << h;
    EXPECT_NEAR(hit->distance_m, h + m.p_body_m.z(), 1e-9) << h;
  }
}

TEST(LidarRangeFinder, RolledByThetaSeesTheSlantRange) {
  Rig r;
  const LidarMount m = mount();
  // Rolling about x leaves the mount's x alone; its depth d below the centre of
  // mass drops to d cos(theta) and the beam runs 1/cos(theta) longer.
  ASSERT_NEAR(m.p_body_m.y(), 0.0, 1e-12);
  const double h = 4.0;
  const double d = -m.p_body_m.z();
  for (const double deg : {5.0, 15.0, 30.0}) {
    const double theta = deg * std::numbers::pi / 180.0;
    hold_pose(r.mav.ode_body(), {0, 0, h}, theta);
    const auto hit = cast_mounted_beam(r.world, r.mav.ode_body(), m, 40.0);
    ASSERT_TRUE(hit) << deg;
    EXPECT_NEAR(hit->distance_m, (h - d * std::cos(theta)) / std::cos(theta), 1e-9) << deg;
  }
  // A mount at the centre of mass sees exactly h / cos(theta).
  LidarMount centre = m;
  centre.p_body_m.setZero();
  hold_pose(r.mav.ode_body(), {0, 0, h}, 0.4);
  const auto hit = cast_mounted_beam(r.world, r.mav.ode_body(), centre, 40.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance_m, h / std::cos(0.4), 1e-9);
}

TEST(LidarRangeFinder, OverTheLandingPlatformSeesItsTop) {
  Rig r;
  const auto arena = world::ArenaParams::load_named(test::models_dir(), "mbzirc2017");
  world::LandingVehicle vehicle(r.world, arena.landing_vehicle, 10.0);
  const LidarMount m = mount();
  const Eigen::Vector3d top = vehicle.platform_top_world_m(r.world.time_s());
  const double h = 5.0;
  // The beam origin right over the platform centre.
  hold_pose(r.mav.ode_body(), {top.x() - m.p_body_m.x(), top.y() - m.p_body_m.y(), h});
  const auto hit = cast_mounted_beam(r.world, r.mav.ode_body(), m, 40.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->geom, vehicle.platform_geom());
  EXPECT_NEAR(hit->distance_m, h + m.p_body_m.z() - arena.landing_vehicle.platform_top_height_m,
              1e-9);
}

TEST(LidarRangeFinder, BeyondMaximumRangeThereIsNoReturn) {
  Rig r;
  const auto p = lidar_params();
  const LidarMount m = mount();
  LidarRangeFinder lidar(r.world, r.mav.ode_body(), m, p, 5);
  hold_pose(r.mav.ode_body(), {0, 0, p.max_range_m - m.p_body_m.z() + 0.5});
  r.world.step_until(0.1);
  ASSERT_GT(lidar.samples(), 0);
  EXPECT_FALSE(lidar.true_range_m());
  EXPECT_EQ(lidar.latest().status, sensors::LidarReturn::kNoReturn);
  EXPECT_EQ(lidar.latest().distance_cm, p.no_return_distance_cm);
  // Just inside the range there is a return again.
  hold_pose(r.mav.ode_body(), {0, 0, p.max_range_m - m.p_body_m.z() - 0.5});
  r.world.step_until(0.2);
  ASSERT_TRUE(lidar.true_range_m());
  EXPECT_NEAR(*lidar.true_range_m(), p.max_range_m - 0.5, 1e-9);
  EXPECT_EQ(lidar.latest().status, sensors::LidarReturn::kOk);
}

TEST(LidarRangeFinder, OwnGeomsNeverBlockTheBeam) {
  Rig r;
  // From the centre of mass the beam starts inside the MAV's frame box and passes
  // between its feet; the MAV's own geoms are skipped, so it sees the ground.
  LidarMount centre = mount();
  centre.p_body_m.setZero();
  hold_pose(r.mav.ode_body(), {0, 0, 2.0});
  const auto skipped = cast_mounted_beam(r.world, r.mav.ode_body(), centre, 40.0);
  ASSERT_TRUE(skipped);
  EXPECT_EQ(skipped->geom, r.world.ground_geom());
  EXPECT_NEAR(skipped->distance_m, 2.0, 1e-9);
  // Not skipped, the same ray reports the frame: the test would catch a MAV seeing itself.
  const auto raw = r.world.cast_ray({0, 0, 2.0}, -Eigen::Vector3d::UnitZ(), 40.0);
  ASSERT_TRUE(raw);
  EXPECT_EQ(r.world.geom_owner(raw->geom), r.mav.actor());
  // A beam aimed through a foot pad sees the ground, not the pad.
  LidarMount at_foot = centre;
  at_foot.p_body_m = r.mav.params().feet.positions_body_m[0];
  const auto through_foot = cast_mounted_beam(r.world, r.mav.ode_body(), at_foot, 40.0);
  ASSERT_TRUE(through_foot);
  EXPECT_EQ(through_foot->geom, r.world.ground_geom());
}

TEST(LidarRangeFinder, SamplesAtItsRateIntoTheErrorModel) {
  Rig r;
  const auto p = lidar_params();
  const LidarMount m = mount();
  LidarRangeFinder lidar(r.world, r.mav.ode_body(), m, p, 9);
  const double h = 3.0;
  hold_pose(r.mav.ode_body(), {0, 0, h});
  r.world.step_until(1.0);
  EXPECT_EQ(lidar.samples(), std::lround(m.sample_rate_hz));
  EXPECT_TRUE(lidar.take_fresh());
  EXPECT_FALSE(lidar.take_fresh());
  r.world.step();
  EXPECT_FALSE(lidar.take_fresh()) << "no new sample within one physics step";
  // The reading is the true range with the datasheet's error (2 % systematic + 4 sigma).
  const double truth = h + m.p_body_m.z();
  ASSERT_TRUE(lidar.true_range_m());
  EXPECT_NEAR(*lidar.true_range_m(), truth, 1e-9);
  EXPECT_NEAR(lidar.latest().distance_cm / 100.0, truth, 0.02 * truth + 4 * p.near_sigma_m + 0.01);
  EXPECT_EQ(lidar.latest().status, sensors::LidarReturn::kOk);
}

}  // namespace
}  // namespace rig::payload
