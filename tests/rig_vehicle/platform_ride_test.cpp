// A MAV parked on the moving platform (motors off) through a straight, the
// curve and the next straight: the foot magnets hold it even on a slippery
// plate, without them it slides off that plate (the curve needs v^2/R =
// 0.87 m/s^2, more than the friction of the slippery plate can give), and on
// the dry plate friction alone holds it.
#include <gtest/gtest.h>

#include <cmath>

#include "flight_fixture.hpp"
#include "rig/world/landing_vehicle.hpp"

namespace rig::vehicle {
namespace {

struct Ride {
  double max_offset_m = 0.0;  // horizontal distance from the platform centre
  bool fell_off = false;
  int feet_on_platform = 0;  // foot-platform pairs touching at the end (truth)
  int switches_closed = 0;   // at the end
};

Ride ride(bool magnets, double platform_mu) {
  const std::string models = test::models_dir();
  world::World w(world::WorldParams::load_default(models), 9);
  const world::ArenaParams arena = world::ArenaParams::load_named(models, "mbzirc2017");
  world::LandingVehicle vehicle(w, arena.landing_vehicle, 0.0);  // start of a straight
  if (platform_mu >= 0.0) {
    const world::MaterialId m = w.add_material({"slippery_steel", platform_mu, true});
    w.set_geom_material(vehicle.platform_geom(), m);
  }
  const Matrice100Params mp = Matrice100Params::load_default(models);
  const world::TrackPose start = vehicle.pose_at(0.0);
  const Eigen::Vector3d top = vehicle.platform_top_world_m(0.0);
  Matrice100 mav(w, mp, "mav", top + Eigen::Vector3d(0, 0, test::standing_height_m(mp) + 0.001),
                 start.heading_rad);
  const double v = vehicle.schedule().speed_m_s(0.0);
  dBodySetLinearVel(mav.ode_body(), v * std::cos(start.heading_rad),
                    v * std::sin(start.heading_rad), 0.0);
  mav.set_magnets(magnets);
  Ride r;
  const double half = 0.5 * std::min(arena.landing_vehicle.platform_box_m.x(),
                                     arena.landing_vehicle.platform_box_m.y());
  while (w.time_s() < 45.0) {
    w.step();
    const Eigen::Vector3d c = vehicle.platform_top_world_m(w.time_s());
    const Eigen::Vector3d p = mav.state().p_world_m;
    r.max_offset_m = std::max(r.max_offset_m, (p - c).head<2>().norm());
    if ((p - c).head<2>().norm() > half || p.z() < c.z()) r.fell_off = true;
  }
  for (const world::ContactTruth& t : w.truth().contacts) {
    for (int i = 0; i < 4; ++i) {
      const bool pair = (t.geom_a == mav.foot_geom(i) && t.geom_b == vehicle.platform_geom()) ||
                        (t.geom_b == mav.foot_geom(i) && t.geom_a == vehicle.platform_geom());
      r.feet_on_platform += pair ? 1 : 0;
    }
  }
  for (bool closed : mav.foot_switches()) r.switches_closed += closed ? 1 : 0;
  return r;
}

TEST(PlatformRide, MagnetsHoldTheMavThroughTheCurvesEvenOnASlipperyPlate) {
  const Ride r = ride(true, 0.003);
  EXPECT_FALSE(r.fell_off);
  EXPECT_LT(r.max_offset_m, 0.05);
  EXPECT_EQ(r.feet_on_platform, 4);
  EXPECT_EQ(r.switches_closed, Matrice100::kSwitches);
}

TEST(PlatformRide, WithoutMagnetsItSlidesOffTheSlipperyPlate) {
  const Ride r = ride(false, 0.003);
  EXPECT_TRUE(r.fell_off);
  EXPECT_EQ(r.feet_on_platform, 0);
}

TEST(PlatformRide, OnTheDryPlateFrictionAloneHoldsIt) {
  const Ride r = ride(false, -1.0);
  EXPECT_FALSE(r.fell_off);
  EXPECT_LT(r.max_offset_m, 0.05);
}

}  // namespace
}  // namespace rig::vehicle
