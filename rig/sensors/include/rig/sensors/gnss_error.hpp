#pragma once
// GNSS error models: an atmospheric error common to every receiver in the
// arena (first-order Gauss-Markov per axis, correlation time of minutes), and
// per-receiver white noise, multipath, satellites/DOP and outages.
// Parameters: models/sensors/gnss.yaml.

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/sensors/gauss_markov.hpp"

namespace rig::sensors {

struct GnssAtmosphereParams {
  double sigma_horizontal_m = 4.0;    //!< stationary sigma per horizontal axis [m]
  double sigma_vertical_m = 6.0;      //!< stationary sigma of the vertical axis [m]
  double correlation_time_s = 600.0;  //!< correlation time [s]
  //! Reads the `atmosphere` map of models/sensors/gnss.yaml.
  static GnssAtmosphereParams load(const firmware_bridge::params::ParameterNode& node);
};

//! The slowly varying error shared by all receivers (ionosphere, troposphere,
//! orbit and clock errors), in the arena's NED frame.
class GnssAtmosphericError {
 public:
  //! Starts from a draw of the stationary distribution.
  GnssAtmosphericError(const GnssAtmosphereParams& p, std::uint64_t seed);
  //! Advances by `dt_s` [s].
  void step(double dt_s);
  //! Current error [m], NED, including fault scale and offset.
  Eigen::Vector3d error_ned_m() const;
  //! Fault hook: multiplies the process (GNSS drift scale), 1 = nominal.
  void set_scale(double scale) { scale_ = scale; }
  //! Fault hook: adds a constant offset [m] (GNSS jump).
  void set_offset_ned_m(const Eigen::Vector3d& offset) { offset_ned_m_ = offset; }
  //! Steps once up to the simulated time `t_s` [s]; later calls for the same
  //! time do nothing, so every receiver sharing this error may call it.
  void advance_to(double t_s);

 private:
  double t_s_ = 0.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  GaussMarkov north_, east_, down_;
  double scale_ = 1.0;
  Eigen::Vector3d offset_ned_m_ = Eigen::Vector3d::Zero();
};

struct GnssReceiverParams {
  double noise_horizontal_m = 0.3;         //!< white position noise per horizontal axis [m]
  double noise_vertical_m = 0.6;           //!< white position noise, vertical [m]
  double noise_velocity_m_s = 0.05;        //!< white velocity noise per axis [m/s]
  double multipath_sigma_m = 0.2;          //!< multipath, stationary sigma per horizontal axis [m]
  double multipath_time_s = 10.0;          //!< multipath correlation time [s]
  int satellites_nominal = 12;             //!< satellites used in open sky
  int satellites_min = 6;                  //!< fewest satellites with a fix
  double satellite_change_rate_hz = 0.02;  //!< rate of +-1 changes of the satellite count [1/s]
  double hdop_nominal = 0.8;               //!< HDOP with the nominal satellite count
  double vdop_ratio = 1.6;                 //!< VDOP / HDOP
  double uere_m = 2.5;          //!< user equivalent range error behind the accuracy estimate [m]
  double outage_rate_hz = 0.0;  //!< rate of random outages [1/s]
  double outage_mean_duration_s = 5.0;  //!< mean duration of a random outage [s]
  //! Reads the `receiver` map of models/sensors/gnss.yaml.
  static GnssReceiverParams load(const firmware_bridge::params::ParameterNode& node);
};

//! What a receiver reports for one epoch, in the arena's NED frame.
struct GnssMeasurement {
  bool has_fix = false;                                 //!< false during an outage
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();    //!< measured position [m]
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();  //!< measured velocity [m/s]
  int satellites_used = 0;                              //!< satellites in the solution
  double hdop = 99.99;                                  //!< horizontal DOP
  double vdop = 99.99;                                  //!< vertical DOP
  double pdop = 99.99;                                  //!< position DOP
  double horizontal_accuracy_m = 0.0;                   //!< receiver's 1-sigma estimate [m]
  double vertical_accuracy_m = 0.0;                     //!< receiver's 1-sigma estimate [m]
};

//! One receiver: truth + common atmosphere + its own noise, with outages.
class GnssReceiverModel {
 public:
  GnssReceiverModel(const GnssReceiverParams& p, std::uint64_t seed);
  //! Advances by `dt_s` and returns the measurement of true position/velocity.
  GnssMeasurement step(double dt_s, const Eigen::Vector3d& p_true_ned_m,
                       const Eigen::Vector3d& v_true_ned_m_s,
                       const Eigen::Vector3d& atmosphere_ned_m);
  //! Fault hook: forces an outage while true.
  void set_forced_outage(bool on) { forced_outage_ = on; }
  //! Fault hook: adds a constant offset to this receiver's position [m, NED] (GNSS jump).
  void set_offset_ned_m(const Eigen::Vector3d& offset) { offset_ned_m_ = offset; }
  const Eigen::Vector3d& offset_ned_m() const { return offset_ned_m_; }
  //! True while a random or forced outage lasts.
  bool in_outage() const { return forced_outage_ || outage_left_s_ > 0.0; }

 private:
  void update_outage(double dt_s);
  void update_satellites(double dt_s);

  GnssReceiverParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  GaussMarkov multipath_north_, multipath_east_;
  int satellites_;
  double outage_left_s_ = 0.0;
  bool forced_outage_ = false;
  Eigen::Vector3d offset_ned_m_ = Eigen::Vector3d::Zero();
};

}  // namespace rig::sensors
