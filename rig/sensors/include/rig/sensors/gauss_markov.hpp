#pragma once
// First-order Gauss-Markov process with exact discretisation, the building
// block of every slowly varying sensor error here.
//
//   dx = -x/tau dt + q dW,  stationary variance sigma^2 = q^2 tau / 2
//
// Sampled exactly over any step dt (no dependence on the physics rate, unlike
// PX4's GPS plugin which applies its per-step update regardless of dt):
//
//   x_{k+1} = phi x_k + sigma sqrt(1 - phi^2) w_k,   phi = exp(-dt/tau),  w_k ~ N(0, 1)

namespace rig::sensors {

class GaussMarkov {
 public:
  //! `sigma` stationary standard deviation [unit of x], `tau_s` correlation time [s] (> 0).
  GaussMarkov(double sigma, double tau_s);
  //! Stationary sigma from a random-walk density `q` [unit/sqrt(s)] and `tau_s`.
  static GaussMarkov from_random_walk(double q, double tau_s);

  //! Advances by `dt_s` using the standard normal draw `w`; returns the new value.
  double step(double dt_s, double w);
  //! Current value.
  double value() const { return x_; }
  //! Sets the current value (e.g. a draw from the stationary distribution).
  void set(double x) { x_ = x; }
  double sigma() const { return sigma_; }
  double tau_s() const { return tau_s_; }

 private:
  double sigma_;
  double tau_s_;
  double x_ = 0.0;
  // Cache of the coefficients for the last dt, since callers use a fixed step.
  double cached_dt_s_ = -1.0;
  double phi_ = 1.0;
  double gain_ = 0.0;
};

}  // namespace rig::sensors
