// Contact switches: bounce only right after a change and settled after it; stuck faults.
#include "rig/sensors/contact_switch.hpp"

#include <gtest/gtest.h>

#include "stats.hpp"

namespace rig::sensors {
namespace {

ContactSwitchParams params() {
  return ContactSwitchParams::load(test::load_model("sensors/contact_switches.yaml"));
}

TEST(ContactSwitchBank, BouncesOnlyWithinTheBounceTimeAfterAChange) {
  const ContactSwitchParams p = params();
  const double dt = 1e-4;  // 10 kHz to resolve the chatter
  int extra_transitions = 0, touchdowns = 0;
  for (int seed = 0; seed < 200; ++seed) {
    ContactSwitchBank bank(p, 8, seed);
    std::uint8_t last = 0;
    int transitions = 0;
    for (int k = 0; k < 200; ++k) {  // 20 ms: contact closes at 5 ms
      const std::uint8_t contacts = k >= 50 ? 0x01 : 0x00;
      const std::uint8_t out = bank.step(dt, contacts);
      if ((out ^ last) & 0x01) {
        ++transitions;
        // Every transition lies within the bounce time after the change.
        EXPECT_LE((k - 50) * dt, p.bounce_duration_s + 1e-9);
        EXPECT_GE(k, 50);
      }
      EXPECT_EQ(out & 0xFE, 0);  // the other switches never move
      last = out;
    }
    EXPECT_EQ(last, 0x01);  // settled closed
    extra_transitions += transitions - 1;
    ++touchdowns;
  }
  // Expected toggles while bouncing: rate x duration = 6, minus the settle; plenty of chatter.
  EXPECT_GT(static_cast<double>(extra_transitions) / touchdowns, 2.0);
}

TEST(ContactSwitchBank, NoBounceConfiguredMeansCleanEdges) {
  ContactSwitchParams p;
  p.bounce_duration_s = 0.0;
  ContactSwitchBank bank(p, 2, 1);
  EXPECT_EQ(bank.step(0.001, 0x02), 0x02);
  EXPECT_EQ(bank.step(0.001, 0x01), 0x01);
}

TEST(ContactSwitchBank, StuckFaults) {
  ContactSwitchParams p;
  p.bounce_duration_s = 0.0;
  ContactSwitchBank bank(p, 8, 1);
  bank.set_fault(3, SwitchFault::kStuckOpen);
  bank.set_fault(5, SwitchFault::kStuckClosed);
  EXPECT_EQ(bank.step(0.001, 0xFF), 0xF7);
  EXPECT_EQ(bank.step(0.001, 0x00), 0x20);
  bank.set_fault(3, SwitchFault::kNone);
  EXPECT_EQ(bank.step(0.001, 0x08), 0x28);
  EXPECT_THROW(bank.set_fault(8, SwitchFault::kNone), std::out_of_range);
}

}  // namespace
}  // namespace rig::sensors
