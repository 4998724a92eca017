#pragma once
// Battery state of charge from the electrical power drawn: rotor shaft power
// q*w^3 over the drive efficiency, plus the avionics. Voltage falls linearly
// with the usable charge (a first model; sag under load is not modelled).

#include <array>

#include "rig/vehicle/matrice100_params.hpp"

namespace rig::vehicle {

class Battery {
 public:
  Battery(const BatteryParams& battery, const RotorParams& rotors);
  //! Draws the power for rotor speeds `omega` over `dt_s`.
  void step(const std::array<double, 4>& omega_rad_s, double dt_s);
  //! Electrical power of rotor speeds `omega` [W].
  double power_w(const std::array<double, 4>& omega_rad_s) const;
  //! Usable charge left, 1 full to 0 empty.
  double state_of_charge() const { return soc_; }
  //! Terminal voltage [V].
  double voltage_v() const;
  //! Sets the charge (scenario start).
  void set_state_of_charge(double soc);

 private:
  BatteryParams battery_;
  RotorParams rotors_;
  double soc_ = 1.0;
};

}  // namespace rig::vehicle
