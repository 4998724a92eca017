// The battery against the airframe's published endurance: hover time 22 min
// with a TB47D and no payload, 17 min with 0.5 kg, 13 min with 1 kg
// (shared/spec/devices.md), from the hover rotor speed w = sqrt(m g / 4 k).
#include "rig/vehicle/battery.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "flight_fixture.hpp"

namespace rig::vehicle {
namespace {

double hover_minutes(const Matrice100Params& p, double payload_kg) {
  Battery b(p.battery, p.rotors);
  const double w =
      std::sqrt((p.airframe.mass_kg + payload_kg) * 9.80665 / 4.0 / p.rotors.thrust_coefficient);
  double t = 0.0;
  while (b.state_of_charge() > 0.0 && t < 7200.0) {
    b.step({w, w, w, w}, 1.0);
    t += 1.0;
  }
  return t / 60.0;
}

TEST(Battery, HoverEnduranceMatchesThePublishedFigures) {
  const Matrice100Params p = Matrice100Params::load_default(test::models_dir());
  EXPECT_NEAR(hover_minutes(p, 0.0), 22.0, 22.0 * 0.1);
  EXPECT_NEAR(hover_minutes(p, 0.5), 17.0, 17.0 * 0.1);
  EXPECT_NEAR(hover_minutes(p, 1.0), 13.0, 13.0 * 0.1);
}

TEST(Battery, VoltageFallsFromFullToEmpty) {
  const Matrice100Params p = Matrice100Params::load_default(test::models_dir());
  Battery b(p.battery, p.rotors);
  EXPECT_DOUBLE_EQ(b.voltage_v(), p.battery.voltage_full_v);
  b.set_state_of_charge(0.0);
  EXPECT_DOUBLE_EQ(b.voltage_v(), p.battery.voltage_empty_v);
}

}  // namespace
}  // namespace rig::vehicle
