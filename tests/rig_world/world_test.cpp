// The ODE world against closed-form mechanics: free fall in vacuum, fall with
// quadratic drag (v = v_t tanh(g t / v_t)), resting contact at the right height
// with begin events, and bitwise reproducibility per seed.
#include "rig/world/world.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "test_support.hpp"
#include "test_support/byte_hash.hpp"

namespace rig::world {
namespace {

WorldParams params() {
  return WorldParams::load_default(test::models_dir());
}

dBodyID make_box(World& w, double mass, const Eigen::Vector3d& size, const Eigen::Vector3d& p,
                 const Eigen::Vector3d& drag = Eigen::Vector3d::Zero()) {
  dBodyID b = dBodyCreate(w.ode_world());
  dMass m;
  dMassSetBoxTotal(&m, mass, size.x(), size.y(), size.z());
  dBodySetMass(b, &m);
  dBodySetPosition(b, p.x(), p.y(), p.z());
  dGeomID g = dCreateBox(w.ode_space(), size.x(), size.y(), size.z());
  dGeomSetBody(g, b);
  const MaterialId mat = w.add_material({"box", 0.5, false});
  w.add_geom(g, "box", mat, -1);
  w.add_body(b, "box", drag);
  return b;
}

TEST(World, FreeFallInVacuumMatchesGravityWithinATenthOfAPercent) {
  WorldParams p = params();
  p.air_density_kg_m3 = 0.0;
  World w(p, 1);
  dBodyID b = make_box(w, 2.0, {0.2, 0.2, 0.2}, {0, 0, 100});
  w.step_until(2.0);
  const double fallen = 100.0 - dBodyGetPosition(b)[2];
  const double g_measured = 2.0 * fallen / (2.0 * 2.0);
  EXPECT_NEAR(g_measured, p.gravity_m_s2, p.gravity_m_s2 * 1e-3);
  EXPECT_NEAR(-dBodyGetLinearVel(b)[2] / 2.0, p.gravity_m_s2, p.gravity_m_s2 * 1e-3);
}

TEST(World, FallWithQuadraticDragFollowsTheTanhLaw) {
  WorldParams p = params();
  World w(p, 1);
  const double mass = 2.0;
  const Eigen::Vector3d cda(0.1, 0.1, 0.3);
  dBodyID b = make_box(w, mass, {0.2, 0.2, 0.2}, {0, 0, 500}, cda);
  const double k = 0.5 * p.air_density_kg_m3 * cda.z() / mass;
  const double vt = std::sqrt(p.gravity_m_s2 / k);
  for (double t : {1.0, 2.0, 4.0, 6.0}) {
    w.step_until(t);
    const double expected = vt * std::tanh(p.gravity_m_s2 * t / vt);
    EXPECT_NEAR(-dBodyGetLinearVel(b)[2], expected, expected * 2e-3) << "t " << t;
  }
}

TEST(World, BoxComesToRestOnTheGroundAndContactBeginsOnce) {
  World w(params(), 1);
  dBodyID b = make_box(w, 2.0, {0.4, 0.4, 0.2}, {0, 0, 0.3});
  int begins = 0;
  int ends = 0;
  w.set_truth_callback([&](const TruthFrame& f) {
    for (const ContactEvent& e : f.events) (e.kind == ContactEvent::Kind::kBegin ? begins : ends)++;
  });
  w.step_until(2.0);
  // Resting penetration: weight shared by the contact springs (4 points).
  const double depth = 2.0 * w.params().gravity_m_s2 / (4.0 * w.params().contact_stiffness_n_m);
  EXPECT_NEAR(dBodyGetPosition(b)[2], 0.1 - depth, 0.5e-3);
  EXPECT_LT(std::abs(dBodyGetLinearVel(b)[2]), 1e-4);
  EXPECT_EQ(begins, 1);
  EXPECT_EQ(ends, 0);
  ASSERT_EQ(w.truth().contacts.size(), 1u);
  EXPECT_EQ(w.truth().contacts[0].geom_a, w.ground_geom());
}

std::uint64_t run_hash(std::uint64_t seed) {
  WorldParams p = params();
  p.wind.steady_world_m_s = {4.0, 1.0, 0.0};
  p.wind.gust_std_horizontal_m_s = 1.5;
  p.wind.gust_std_vertical_m_s = 0.5;
  World w(p, seed);
  for (int i = 0; i < 6; ++i) {
    dBodyID b =
        make_box(w, 1.0, {0.3, 0.2, 0.1}, {0.05 * i, 0.31 * i, 0.2 + 0.25 * i}, {0.05, 0.05, 0.05});
    dBodySetAngularVel(b, 1.0 * i, 0.5, -0.3 * i);
  }
  test_support::ByteHash hash;
  w.set_truth_callback([&](const TruthFrame& f) {
    for (const BodyTruth& b : f.bodies) {
      hash.add(b.p_world_m.data(), sizeof(double) * 3);
      hash.add(b.q_world_body.coeffs().data(), sizeof(double) * 4);
      hash.add(b.v_world_m_s.data(), sizeof(double) * 3);
    }
    for (const ContactTruth& c : f.contacts) hash.add(&c.max_depth_m, sizeof(double));
  });
  w.step_until(3.0);
  return hash.value;
}

TEST(World, SameSeedGivesBitwiseIdenticalTruthAndOtherSeedsDiffer) {
  const std::uint64_t a = run_hash(11);
  EXPECT_EQ(a, run_hash(11));
  EXPECT_NE(a, run_hash(12));
}

TEST(World, InterleavedWorldsStayReproducible) {
  // Two worlds stepped alternately give the same traces as each stepped alone.
  WorldParams p = params();
  World a(p, 5);
  World b(p, 5);
  World alone(p, 5);
  dBodyID ba = make_box(a, 1.0, {0.3, 0.2, 0.1}, {0, 0, 0.3});
  make_box(b, 1.0, {0.3, 0.2, 0.1}, {0, 0, 0.3});
  dBodyID bl = make_box(alone, 1.0, {0.3, 0.2, 0.1}, {0, 0, 0.3});
  for (dBodyID body : {ba, bl}) dBodySetAngularVel(body, 3.0, 2.0, 1.0);
  for (int i = 0; i < 1500; ++i) {
    a.step();
    b.step();
  }
  alone.step_until(1.5);
  EXPECT_EQ(std::memcmp(dBodyGetPosition(ba), dBodyGetPosition(bl), sizeof(dReal) * 3), 0);
}

}  // namespace
}  // namespace rig::world
