#pragma once
// Mechanical contact switches (the landing MAV's eight foot switches, the
// gripper's rod switch): the world says which contacts touch; the switches
// report that with contact bounce after every change, and with stuck faults.
// Parameters: models/sensors/contact_switches.yaml.

#include <array>
#include <cstdint>
#include <random>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::sensors {

struct ContactSwitchParams {
  double bounce_duration_s = 0.004;       //!< chatter after a change of contact [s]
  double bounce_toggle_rate_hz = 1500.0;  //!< rate of random toggles while bouncing [1/s]
  static ContactSwitchParams load(const firmware_bridge::params::ParameterNode& node);
};

enum class SwitchFault : std::uint8_t { kNone, kStuckOpen, kStuckClosed };

//! Up to eight switches, bit i = switch i.
class ContactSwitchBank {
 public:
  static constexpr int kMaxSwitches = 8;
  ContactSwitchBank(const ContactSwitchParams& p, int count, std::uint64_t seed);
  //! Advances by `dt_s` with the true contacts (bit i = contact i touching); returns
  //! the switch outputs (bit i = switch i closed).
  std::uint8_t step(double dt_s, std::uint8_t contacts);
  //! Fault hook: switch `index` stuck open, stuck closed or healthy.
  void set_fault(int index, SwitchFault fault);
  std::uint8_t outputs() const { return outputs_; }

 private:
  ContactSwitchParams p_;
  int count_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::uint8_t contacts_ = 0;
  std::uint8_t raw_ = 0;  // outputs before faults
  std::uint8_t outputs_ = 0;
  std::array<double, kMaxSwitches> bounce_left_s_{};
  std::array<SwitchFault, kMaxSwitches> faults_{};
};

}  // namespace rig::sensors
