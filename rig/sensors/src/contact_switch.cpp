#include "rig/sensors/contact_switch.hpp"

#include <cmath>
#include <stdexcept>

namespace rig::sensors {

ContactSwitchParams ContactSwitchParams::load(const firmware_bridge::params::ParameterNode& n) {
  ContactSwitchParams p;
  p.bounce_duration_s = n.number("bounce_duration_s", 0.0, 1.0);
  p.bounce_toggle_rate_hz = n.number("bounce_toggle_rate_hz", 0.0, 1e6);
  return p;
}

ContactSwitchBank::ContactSwitchBank(const ContactSwitchParams& p, int count, std::uint64_t seed)
    : p_(p), count_(count), rng_(seed) {
  if (count < 1 || count > kMaxSwitches) {
    throw std::invalid_argument("ContactSwitchBank: count must be 1..8");
  }
}

void ContactSwitchBank::set_fault(int index, SwitchFault fault) {
  if (index < 0 || index >= count_) throw std::out_of_range("ContactSwitchBank: no such switch");
  faults_[static_cast<std::size_t>(index)] = fault;
}

std::uint8_t ContactSwitchBank::step(double dt_s, std::uint8_t contacts) {
  const double p_toggle = -std::expm1(-p_.bounce_toggle_rate_hz * dt_s);
  std::uint8_t out = 0;
  for (int i = 0; i < count_; ++i) {
    const auto bit = static_cast<std::uint8_t>(1u << i);
    const auto idx = static_cast<std::size_t>(i);
    const double u = uniform_(rng_);  // drawn every step so faults do not shift the sequence
    if ((contacts ^ contacts_) & bit) bounce_left_s_[idx] = p_.bounce_duration_s;
    if (bounce_left_s_[idx] > 0.0) {
      bounce_left_s_[idx] -= dt_s;
      if (bounce_left_s_[idx] > 0.0 && u < p_toggle) {
        raw_ ^= bit;  // chatter
      } else if (bounce_left_s_[idx] <= 0.0) {
        raw_ = static_cast<std::uint8_t>((raw_ & ~bit) | (contacts & bit));  // settled
      }
    } else {
      raw_ = static_cast<std::uint8_t>((raw_ & ~bit) | (contacts & bit));
    }
    bool closed = (raw_ & bit) != 0;
    if (faults_[idx] == SwitchFault::kStuckOpen) closed = false;
    if (faults_[idx] == SwitchFault::kStuckClosed) closed = true;
    if (closed) out |= bit;
  }
  contacts_ = contacts;
  outputs_ = out;
  return out;
}

}  // namespace rig::sensors
