#include "rig/sensors/gauss_markov.hpp"

#include <cmath>
#include <stdexcept>

namespace rig::sensors {

GaussMarkov::GaussMarkov(double sigma, double tau_s) : sigma_(sigma), tau_s_(tau_s) {
  if (!(tau_s > 0.0) || !(sigma >= 0.0)) {
    throw std::invalid_argument("GaussMarkov: need sigma >= 0 and tau_s > 0");
  }
}

GaussMarkov GaussMarkov::from_random_walk(double q, double tau_s) {
  return GaussMarkov(q * std::sqrt(tau_s / 2.0), tau_s);
}

double GaussMarkov::step(double dt_s, double w) {
  if (dt_s != cached_dt_s_) {
    phi_ = std::exp(-dt_s / tau_s_);
    // 1 - phi^2 via expm1 keeps precision for dt << tau.
    gain_ = sigma_ * std::sqrt(-std::expm1(-2.0 * dt_s / tau_s_));
    cached_dt_s_ = dt_s;
  }
  x_ = phi_ * x_ + gain_ * w;
  return x_;
}

}  // namespace rig::sensors
