#include "rig/vehicle/battery.hpp"

#include <algorithm>

namespace rig::vehicle {

Battery::Battery(const BatteryParams& battery, const RotorParams& rotors)
    : battery_(battery), rotors_(rotors) {}

double Battery::power_w(const std::array<double, 4>& omega_rad_s) const {
  double shaft = 0.0;
  for (double w : omega_rad_s) shaft += rotors_.torque_coefficient * w * w * w;
  return shaft / rotors_.efficiency + battery_.avionics_power_w;
}

void Battery::step(const std::array<double, 4>& omega_rad_s, double dt_s) {
  const double usable_j = battery_.capacity_wh * 3600.0 * battery_.usable_fraction;
  soc_ = std::max(0.0, soc_ - power_w(omega_rad_s) * dt_s / usable_j);
}

double Battery::voltage_v() const {
  return battery_.voltage_empty_v + soc_ * (battery_.voltage_full_v - battery_.voltage_empty_v);
}

void Battery::set_state_of_charge(double soc) {
  soc_ = std::clamp(soc, 0.0, 1.0);
}

}  // namespace rig::vehicle
