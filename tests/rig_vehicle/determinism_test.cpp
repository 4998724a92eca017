// Two runs of a gusty flight next to the moving vehicle with the same seed give
// bitwise-identical truth traces; a different seed gives a different trace.
#include <gtest/gtest.h>

#include <cstring>

#include "flight_fixture.hpp"
#include "rig/world/landing_vehicle.hpp"
#include "test_support/byte_hash.hpp"

namespace rig::vehicle {
namespace {

std::uint64_t trace(std::uint64_t seed) {
  const std::string models = test::models_dir();
  world::WorldParams wp = world::WorldParams::load_default(models);
  wp.wind.steady_world_m_s = {5.0, 2.0, 0.0};
  wp.wind.gust_std_horizontal_m_s = 2.0;
  wp.wind.gust_std_vertical_m_s = 0.5;
  test::Flight f(seed, wp);
  world::LandingVehicle vehicle(
      *f.world, world::ArenaParams::load_named(models, "mbzirc2017").landing_vehicle);
  test_support::ByteHash hash;
  f.world->set_truth_callback([&](const world::TruthFrame& t) {
    hash.add(t.t_s);
    for (const auto& b : t.bodies) {
      hash.add(b.p_world_m.data(), 3 * sizeof(double));
      hash.add(b.q_world_body.coeffs().data(), 4 * sizeof(double));
      hash.add(b.v_world_m_s.data(), 3 * sizeof(double));
      hash.add(b.w_world_rad_s.data(), 3 * sizeof(double));
    }
    for (const auto& c : t.contacts) hash.add(c.p_world_m.data(), 3 * sizeof(double));
    for (const auto& e : t.events) hash.add(&e.geom_a, sizeof e.geom_a);
    for (const auto& s : t.switches) hash.add(&s.closed, 1);
    for (const auto& s : t.signals) hash.add(s.value);
  });
  f.hover_at(3.0);
  FlightControllerSetpoint sp;
  sp.horizontal = HorizontalMode::kVelocity;
  sp.x = 2.0;
  f.fly(sp, 3.0);
  return hash.value;
}

TEST(Determinism, SameSeedSameTraceOtherSeedOtherTrace) {
  const std::uint64_t a = trace(21);
  EXPECT_EQ(a, trace(21));
  EXPECT_NE(a, trace(22));
}

}  // namespace
}  // namespace rig::vehicle
