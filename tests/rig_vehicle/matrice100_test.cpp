// The airframe against independent physics: hover thrust m g / 4 per motor
// (about 5.8 N at 2.355 kg, devices.md), free fall at g, the drift a steady wind
// produces through quadratic drag (closed form), the tilt needed to hold
// position in wind, payload, and the foot switches.
#include "rig/vehicle/matrice100.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flight_fixture.hpp"

namespace rig::vehicle {
namespace {

using test::Flight;

TEST(Matrice100, HoverNeedsAboutFivePointEightNewtonsPerMotor) {
  Flight f;
  ASSERT_DOUBLE_EQ(f.params.airframe.mass_kg, 2.355);
  f.hover_at(5.0);
  double sum = 0.0;
  int n = 0;
  f.fly(Flight::height_setpoint(5.0), 3.0, true, [&] {
    for (int i = 0; i < 4; ++i) sum += f.mav->rotor_thrust_n(i);
    n += 4;
  });
  const double per_motor = sum / n;
  const double g = f.world_params.gravity_m_s2;
  EXPECT_NEAR(per_motor, 2.355 * g / 4.0, 2.355 * g / 4.0 * 0.005);
  EXPECT_NEAR(per_motor, 5.8, 0.1);
  EXPECT_LT(f.mav->acceleration_world_m_s2().norm(), 0.05);
  EXPECT_NEAR(f.state().p_world_m.z() - f.mav->flight_controller().home_world_m().z(), 5.0, 0.05);
}

TEST(Matrice100, PayloadRaisesTheHoverThrustByItsWeight) {
  Flight f;
  f.mav->set_payload(0.5, {0.0, 0.0, -0.2});
  EXPECT_DOUBLE_EQ(f.mav->mass_kg(), 2.855);
  f.hover_at(3.0);
  f.fly(Flight::height_setpoint(3.0), 4.0);  // the climb integrator absorbs the unknown mass
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) sum += f.mav->rotor_thrust_n(i);
  EXPECT_NEAR(sum, 2.855 * f.world_params.gravity_m_s2, 0.02 * 2.855 * f.world_params.gravity_m_s2);
  EXPECT_NEAR(f.state().p_world_m.z() - f.mav->flight_controller().home_world_m().z(), 3.0, 0.1);
}

TEST(Matrice100, FreeFallWithMotorsOffMatchesGravityWithinATenthOfAPercent) {
  world::WorldParams wp = world::WorldParams::load_default(test::models_dir());
  wp.air_density_kg_m3 = 0.0;
  Flight f(1, wp);
  dBodySetPosition(f.mav->ode_body(), 0, 0, 60.0);
  f.fly({}, 2.0, false);
  const double fallen = 60.0 - f.state().p_world_m.z();
  EXPECT_NEAR(2.0 * fallen / 4.0, wp.gravity_m_s2, wp.gravity_m_s2 * 1e-3);
  EXPECT_NEAR(f.mav->acceleration_world_m_s2().z(), -wp.gravity_m_s2, wp.gravity_m_s2 * 1e-3);
}

TEST(Matrice100, SteadyWindDriftsALevelVehicleAsQuadraticDragPredicts) {
  world::WorldParams wp = world::WorldParams::load_default(test::models_dir());
  const double w = 6.0;
  Flight f(1, wp);
  f.hover_at(10.0);
  f.world->wind().set_steady_world_m_s({w, 0.0, 0.0});
  FlightControllerSetpoint level;
  level.horizontal = HorizontalMode::kTiltAngle;  // hold level: only drag moves it
  level.vertical = VerticalMode::kClimbRate;
  level.yaw_mode = YawMode::kRate;
  const double x0 = f.state().p_world_m.x();
  const double v0 = f.state().v_world_m_s.x();
  ASSERT_NEAR(v0, 0.0, 0.02);
  const double T = 4.0;
  f.fly(level, T);
  // m du/dt = -k u|u| with u = w - v: u(t) = w / (1 + (k/m) w t),
  // x(t) = w t - (m/k) ln(1 + (k/m) w t).
  const double k = 0.5 * wp.air_density_kg_m3 * f.params.airframe.drag_area_m2.x();
  const double a = k / f.mav->mass_kg();
  const double x_expected = w * T - std::log(1.0 + a * w * T) / a;
  const double v_expected = w - w / (1.0 + a * w * T);
  EXPECT_NEAR(f.state().p_world_m.x() - x0, x_expected, 0.03 * x_expected);
  EXPECT_NEAR(f.state().v_world_m_s.x(), v_expected, 0.03 * v_expected);
}

TEST(Matrice100, HoldingPositionInWindTiltsByTheDragOverTheWeight) {
  world::WorldParams wp = world::WorldParams::load_default(test::models_dir());
  Flight f(1, wp);
  f.hover_at(10.0);
  const double w = 8.0;
  f.world->wind().set_steady_world_m_s({0.0, w, 0.0});
  f.fly(Flight::height_setpoint(10.0), 15.0);  // velocity zero in ground frame
  const double drag = 0.5 * wp.air_density_kg_m3 * f.params.airframe.drag_area_m2.y() * w * w;
  const double expected_roll = std::atan(drag / (f.mav->mass_kg() * wp.gravity_m_s2));
  // Wind along +y pushes to +y; holding against it needs thrust toward -y, which is
  // positive roll in the setpoint's convention.
  EXPECT_NEAR(test::euler_rpy(f.state().q_world_body).x(), expected_roll, 0.1 * expected_roll);
  EXPECT_LT(f.state().v_world_m_s.norm(), 0.05);
}

TEST(Matrice100, FootSwitchesCloseOnTheGroundAndOpenInTheAir) {
  Flight f;
  f.fly({}, 0.5, false);
  for (bool s : f.mav->foot_switches()) EXPECT_TRUE(s);
  f.hover_at(2.0);
  for (bool s : f.mav->foot_switches()) EXPECT_FALSE(s);
}

TEST(Matrice100, ATiltedTouchdownClosesOnlyTheSwitchesThatTouch) {
  Flight f;
  // Rest the vehicle on the two front feet's front edges: pitched nose-down.
  const double pitch = 0.15;
  const dReal q[4] = {std::cos(0.5 * pitch), 0, std::sin(0.5 * pitch), 0};
  dBodySetQuaternion(f.mav->ode_body(), q);
  dBodySetPosition(f.mav->ode_body(), 0, 0, 0.5);
  bool front_closed = false;
  bool any_rear_closed_before_front = false;
  f.fly({}, 2.0, false, [&] {
    const auto& s = f.mav->foot_switches();
    // feet 0 and 3 are in front (x > 0); switch 0 of each sits further forward.
    if (s[0] || s[6]) front_closed = true;
    if (!front_closed && (s[2] || s[3] || s[4] || s[5])) any_rear_closed_before_front = true;
  });
  EXPECT_TRUE(front_closed);
  EXPECT_FALSE(any_rear_closed_before_front);
  // Finally it rocks back onto all four feet.
  for (bool s : f.mav->foot_switches()) EXPECT_TRUE(s);
}

TEST(Matrice100, MagnetsHoldItOnSteelAgainstFullThrustAndReleaseWhenOff) {
  Flight f;
  // A steel plate on the ground, 2 cm thick, under the feet.
  const double thickness = 0.02;
  dGeomID plate = dCreateBox(f.world->ode_space(), 2.0, 2.0, thickness);
  dGeomSetPosition(plate, 0, 0, 0.5 * thickness);
  f.world->add_geom(plate, "steel_plate", f.world->add_material({"steel", 0.6, true}), -1);
  dBodySetPosition(f.mav->ode_body(), 0, 0, thickness + test::standing_height_m(f.params) + 0.001);
  f.mav->set_magnets(true);
  f.fly({}, 0.5, false);
  double total = 0.0;
  for (int i = 0; i < 4; ++i) total += f.mav->magnet_force_n(i);
  EXPECT_NEAR(total, f.params.feet.magnet_force_total_n, 0.01 * f.params.feet.magnet_force_total_n);
  // Four rotors at saturation give less than the magnets' 860 N plus the weight.
  const double z0 = f.state().p_world_m.z();
  f.mav->flight_controller().take_off();
  f.fly({}, 3.0, false);
  EXPECT_LT(f.state().p_world_m.z() - z0, 0.005);
  f.mav->set_magnets(false);
  f.fly({}, 3.0, false);
  EXPECT_GT(f.state().p_world_m.z() - z0, 0.8);
}

TEST(Matrice100, StandingHeightPutsTheFeetOnTheGround) {
  Flight f;
  EXPECT_DOUBLE_EQ(Matrice100::standing_height_m(f.params), test::standing_height_m(f.params));
}

TEST(Matrice100, TruthCarriesEightSwitchesAndTheRotorSignals) {
  Flight f;
  f.world->step();
  int switches = 0;
  for (const auto& s : f.world->truth().switches) switches += s.actor == f.mav->actor();
  EXPECT_EQ(switches, Matrice100::kSwitches);
  bool soc = false;
  for (const auto& s : f.world->truth().signals) {
    soc = soc || std::string(s.name) == "battery_soc";
  }
  EXPECT_TRUE(soc);
}

}  // namespace
}  // namespace rig::vehicle
