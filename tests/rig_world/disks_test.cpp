// The treasure-hunt disks from their file: each one a 0.5 kg, 20 cm cylinder,
// ferromagnetic, where its placement says; a disk dropped on the ground comes to
// rest on its face at half its thickness (minus the contact springs' sag); a
// bad list is refused with the file, line and key.
#include "rig/world/disks.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace rig::world {
namespace {

using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;

DiskFieldParams file() {
  return DiskFieldParams::load_named(test::models_dir(), "treasure_hunt_disks");
}

TEST(Disks, FileGivesTheRulesDisksAtTheirPlaces) {
  const DiskFieldParams p = file();
  EXPECT_DOUBLE_EQ(p.body.mass_kg, 0.5);
  EXPECT_DOUBLE_EQ(p.body.diameter_m, 0.2);
  EXPECT_TRUE(p.body.ferromagnetic);
  ASSERT_EQ(p.disks.size(), 13u);  // the paper's simulation: 13 static objects
  World w(WorldParams::load_default(test::models_dir()), 1);
  Disks disks(w, p);
  ASSERT_EQ(disks.size(), p.disks.size());
  for (std::size_t i = 0; i < disks.size(); ++i) {
    dMass m;
    dBodyGetMass(disks.ode_body(i), &m);
    EXPECT_NEAR(m.mass, 0.5, 1e-12);
    const Eigen::Vector3d top = disks.top_centre_world_m(i);
    EXPECT_NEAR((top - p.disks[i].p_world_m).norm(), p.body.thickness_m, 1e-12);
    EXPECT_TRUE(w.material(w.geom_material(disks.geom(i))).ferromagnetic);
    EXPECT_EQ(w.body_name(disks.body(i)), p.disks[i].name);
    EXPECT_EQ(disks.index_of(disks.ode_body(i)), i);
  }
}

TEST(Disks, DroppedDiskComesToRestFlatOnTheGround) {
  DiskFieldParams p = file();
  p.disks.resize(1);
  p.disks[0].p_world_m = {1.0, 2.0, 0.3};
  const WorldParams wp = WorldParams::load_default(test::models_dir());
  World w(wp, 1);
  Disks disks(w, p);
  w.step_until(2.0);
  const dReal* pos = dBodyGetPosition(disks.ode_body(0));
  // Weight shared by the contact springs of the face (max_contacts_per_pair points).
  const double sag =
      p.body.mass_kg * wp.gravity_m_s2 / (wp.max_contacts_per_pair * wp.contact_stiffness_n_m);
  EXPECT_NEAR(pos[2], 0.5 * p.body.thickness_m - sag, 0.5e-3);
  EXPECT_NEAR(pos[0], 1.0, 1e-3);
  EXPECT_NEAR(pos[1], 2.0, 1e-3);
  EXPECT_LT(std::abs(dBodyGetLinearVel(disks.ode_body(0))[2]), 1e-3);
}

TEST(Disks, DuplicateNamesAndUnknownColoursAreRefused) {
  const std::string body =
      "disk: {mass_kg: 0.5, diameter_m: 0.2, thickness_m: 0.02, friction_mu: 0.5,\n"
      "       ferromagnetic: true, drag_area_m2: [0, 0, 0]}\n";
  const auto error_of = [](const std::string& text) -> std::string {
    try {
      DiskFieldParams::load(ParameterNode::load_text(text, "disks.yaml"));
    } catch (const ParameterError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string dup =
      error_of(body +
               "placements:\n"
               "  - {name: a, colour: red, rgb: [1, 0, 0], p_world_m: [0, 0, 0]}\n"
               "  - {name: a, colour: red, rgb: [1, 0, 0], p_world_m: [1, 0, 0]}\n");
  EXPECT_NE(dup.find("disks.yaml:5"), std::string::npos) << dup;
  EXPECT_NE(dup.find("no other disk"), std::string::npos) << dup;
  const std::string colour = error_of(
      body + "placements:\n  - {name: a, colour: purple, rgb: [1, 0, 0], p_world_m: [0, 0, 0]}\n");
  EXPECT_NE(colour.find("yellow"), std::string::npos) << colour;
}

}  // namespace
}  // namespace rig::world
