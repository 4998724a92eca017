#include "autonomy/estimation/constant_velocity.hpp"

namespace autonomy::estimation {

void ConstantVelocityAxis::reset(double position_m, double position_sigma_m,
                                 double velocity_sigma_m_s) {
  x_[0] = position_m;
  x_[1] = 0.0;
  p_[0][0] = position_sigma_m * position_sigma_m;
  p_[1][1] = velocity_sigma_m_s * velocity_sigma_m_s;
  p_[0][1] = p_[1][0] = 0.0;
}

void ConstantVelocityAxis::predict(double dt_s, double q) {
  if (dt_s <= 0.0) return;
  double pos, vel, pp, vv;
  predicted(dt_s, q, pos, vel, pp, vv);
  // Cross term of F P F^T + Q, F = [1 dt; 0 1], Q of white acceleration.
  const double p01 = p_[0][1] + dt_s * p_[1][1] + q * dt_s * dt_s / 2;
  x_[0] = pos;
  x_[1] = vel;
  p_[0][0] = pp;
  p_[0][1] = p_[1][0] = p01;
  p_[1][1] = vv;
}

void ConstantVelocityAxis::predicted(double dt_s, double q, double& position_m,
                                     double& velocity_m_s, double& position_variance,
                                     double& velocity_variance) const {
  const double dt = dt_s > 0.0 ? dt_s : 0.0;
  position_m = x_[0] + dt * x_[1];
  velocity_m_s = x_[1];
  position_variance =
      p_[0][0] + dt * (p_[1][0] + p_[0][1]) + dt * dt * p_[1][1] + q * dt * dt * dt / 3;
  velocity_variance = p_[1][1] + q * dt;
}

void ConstantVelocityAxis::update(double z, double r) {
  const double s = p_[0][0] + r;
  const double k0 = p_[0][0] / s;
  const double k1 = p_[1][0] / s;
  const double nu = z - x_[0];
  x_[0] += k0 * nu;
  x_[1] += k1 * nu;
  // Scalar update: (I - K H) P, kept symmetric by writing p01 once.
  const double p00 = (1 - k0) * p_[0][0];
  const double p01 = (1 - k0) * p_[0][1];
  const double p11 = p_[1][1] - k1 * p_[0][1];
  p_[0][0] = p00;
  p_[0][1] = p_[1][0] = p01;
  p_[1][1] = p11;
}

}  // namespace autonomy::estimation
