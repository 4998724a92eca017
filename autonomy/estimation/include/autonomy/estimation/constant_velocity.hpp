#pragma once
// One axis of a constant-velocity Kalman filter (state: position, velocity;
// white-acceleration process noise; position measurements only). The target
// filter runs one per dimension, all independent, as the paper's generic
// filter does.

namespace autonomy::estimation {

//! Position/velocity filter of one axis.
class ConstantVelocityAxis {
 public:
  //! Starts at `position_m` with the given standard deviations.
  void reset(double position_m, double position_sigma_m, double velocity_sigma_m_s);
  //! Advances by `dt_s` with acceleration spectral density `q` [m^2/s^3].
  void predict(double dt_s, double q);
  //! Innovation variance of a measurement with variance `r` [m^2].
  double innovation_variance(double r) const { return p_[0][0] + r; }
  //! Innovation of measurement `z` [m].
  double innovation(double z) const { return z - x_[0]; }
  //! Replaces the mean (a motion model other than constant velocity predicted it);
  //! the covariance stays.
  void set_mean(double position_m, double velocity_m_s) {
    x_[0] = position_m;
    x_[1] = velocity_m_s;
  }
  //! Position update with measurement `z` [m] of variance `r` [m^2].
  void update(double z, double r);

  double position_m() const { return x_[0]; }
  double velocity_m_s() const { return x_[1]; }
  double position_variance() const { return p_[0][0]; }
  double velocity_variance() const { return p_[1][1]; }
  //! State predicted `dt_s` ahead without changing this one: {position, velocity}.
  void predicted(double dt_s, double q, double& position_m, double& velocity_m_s,
                 double& position_variance, double& velocity_variance) const;

 private:
  double x_[2] = {0, 0};
  double p_[2][2] = {{0, 0}, {0, 0}};
};

}  // namespace autonomy::estimation
