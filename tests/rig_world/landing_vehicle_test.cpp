// The landing vehicle as the world moves it: the path its body traces over one
// lap has the figure eight's length (within 0.5 %), its speed follows the
// schedule from the arena file (within 1 %), the platform is where the file
// says, and the start position comes from the seed.
#include "rig/world/landing_vehicle.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_support.hpp"

namespace rig::world {
namespace {

ArenaParams arena() {
  return ArenaParams::load_named(test::models_dir(), "mbzirc2017");
}
WorldParams physics() {
  return WorldParams::load_default(test::models_dir());
}

Eigen::Vector2d body_xy(const World& w, BodyId id) {
  const dReal* p = dBodyGetPosition(w.body(id));
  return {p[0], p[1]};
}

TEST(LandingVehicle, LapLengthMatchesTheGeometry) {
  const ArenaParams a = arena();
  World w(physics(), 3);
  LandingVehicle v(w, a.landing_vehicle);
  const double r = a.landing_vehicle.track.circle_radius_m;
  const double c = 0.5 * a.landing_vehicle.track.centre_distance_m;
  const double expected =
      4.0 * std::sqrt(c * c - r * r) + 2.0 * r * (2.0 * std::numbers::pi - 2.0 * std::acos(r / c));
  const double speed = a.landing_vehicle.speeds_m_s.front();
  const double lap_s = expected / speed;
  double travelled = 0.0;
  Eigen::Vector2d last = body_xy(w, v.body());
  const Eigen::Vector2d start = last;
  while (w.time_s() < lap_s - 1e-9) {
    for (int i = 0; i < 10; ++i) w.step();
    const Eigen::Vector2d p = body_xy(w, v.body());
    travelled += (p - last).norm();
    last = p;
  }
  EXPECT_NEAR(travelled, expected, expected * 0.005);
  EXPECT_LT((last - start).norm(), 0.05 * speed) << "one lap returns to the start";
}

TEST(LandingVehicle, SpeedFollowsTheScheduleAndSlowsAfterEightMinutes) {
  const ArenaParams a = arena();
  World w(physics(), 4);
  LandingVehicle v(w, a.landing_vehicle);
  const auto& times = a.landing_vehicle.start_times_s;
  const auto& speeds = a.landing_vehicle.speeds_m_s;
  ASSERT_GE(times.size(), 2u);
  for (double t_probe : {10.0, 70.0, 200.0, times[1] + 20.0, times[1] + 60.0}) {
    w.step_until(t_probe);
    const Eigen::Vector2d p0 = body_xy(w, v.body());
    w.step_until(t_probe + 0.1);
    const double measured = (body_xy(w, v.body()) - p0).norm() / 0.1;
    const double scheduled = t_probe < times[1] ? speeds[0] : speeds[1];
    EXPECT_NEAR(measured, scheduled, scheduled * 0.01) << "t " << t_probe;
  }
}

TEST(LandingVehicle, PlatformTopIsAtTheConfiguredHeightAndHeadingFollowsTheTrack) {
  const ArenaParams a = arena();
  World w(physics(), 4);
  LandingVehicle v(w, a.landing_vehicle);
  w.step_until(5.0);
  const dReal* q = dBodyGetQuaternion(w.body(v.body()));
  const double yaw = 2.0 * std::atan2(q[3], q[0]);
  EXPECT_NEAR(std::remainder(yaw - v.pose_at(w.time_s()).heading_rad, 2 * std::numbers::pi), 0.0,
              1e-3);
  dVector3 top;
  dGeomID g = nullptr;
  for (dGeomID it = dBodyGetFirstGeom(w.body(v.body())); it; it = dBodyGetNextGeom(it)) {
    if (dGeomGetClass(it) == dBoxClass) {
      dVector3 size;
      dGeomBoxGetLengths(it, size);
      if (size[2] < 0.1) g = it;
    }
  }
  ASSERT_NE(g, nullptr);
  dGeomGetRelPointPos(g, 0, 0, 0.5 * a.landing_vehicle.platform_box_m.z(), top);
  EXPECT_NEAR(top[2], a.landing_vehicle.platform_top_height_m, 1e-9);
}

TEST(LandingVehicle, StartPositionComesFromTheSeed) {
  const ArenaParams a = arena();
  World w1(physics(), 100);
  World w2(physics(), 100);
  World w3(physics(), 101);
  LandingVehicle v1(w1, a.landing_vehicle);
  LandingVehicle v2(w2, a.landing_vehicle);
  LandingVehicle v3(w3, a.landing_vehicle);
  EXPECT_EQ(v1.start_s_m(), v2.start_s_m());
  EXPECT_NE(v1.start_s_m(), v3.start_s_m());
  EXPECT_GE(v1.start_s_m(), 0.0);
  EXPECT_LT(v1.start_s_m(), v1.track().length_m());
}

}  // namespace
}  // namespace rig::world
