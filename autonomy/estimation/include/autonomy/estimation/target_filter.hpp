#pragma once
// Landing-target filter (paper Sec. 5.1): position and velocity in the
// allocentric (world) frame, constant velocity, each dimension independent,
// position measurements only; detections of both cameras enter as independent
// observations. Outliers are gated on the Mahalanobis distance of the 2D
// innovation; a run of rejections (the target really moved, or the filter went
// astray) restarts it on the newest detection. The control step reads the
// estimate at 50 Hz through step().
//
// The motion model of the prediction is the paper's constant velocity (the
// default) or a constant turn rate: the mean's velocity turns at a rate estimated
// from how the filtered velocity turns (smoothed, bounded, none when slow), so
// a prediction through the vehicle's curves follows the curve instead of its
// tangent. The covariance stays that of the constant-velocity model.

#include <Eigen/Core>
#include <array>
#include <utility>

#include "autonomy/estimation/constant_velocity.hpp"
#include "autonomy/estimation/estimation_params.hpp"

namespace autonomy::estimation {

//! A target position measurement in the world frame.
struct TargetObservation {
  double stamp_s = 0;                                   //!< image time [s]
  int camera_id = 0;                                    //!< source camera
  Eigen::Vector2d p_world_m = Eigen::Vector2d::Zero();  //!< measured position [m]
  double sigma_m = 0.1;                                 //!< measurement sigma per axis [m]
};

//! The filter's output.
struct TargetEstimate {
  double stamp_s = 0;                                     //!< time of the estimate [s]
  bool valid = false;                                     //!< initialised and not timed out
  Eigen::Vector2d p_world_m = Eigen::Vector2d::Zero();    //!< position [m]
  Eigen::Vector2d v_world_m_s = Eigen::Vector2d::Zero();  //!< velocity [m/s]
  Eigen::Vector2d p_sigma_m = Eigen::Vector2d::Zero();    //!< position sigma per axis [m]
  Eigen::Vector2d v_sigma_m_s = Eigen::Vector2d::Zero();  //!< velocity sigma per axis [m/s]
};

//! What update() did with an observation.
enum class UpdateResult {
  kInitialised = 1,       //!< started the filter
  kAccepted = 0,          //!< fused
  kRejectedOutlier = -1,  //!< outside the gate
  kRejectedStale = -2,    //!< older than max_measurement_age_s
  kRejectedInvalid = -3,  //!< non-finite value or sigma
};

//! Counters of the filter.
struct TargetFilterStats {
  long accepted = 0;         //!< fused observations
  long outliers = 0;         //!< gated out
  long stale = 0;            //!< too old
  long invalid = 0;          //!< non-finite
  long initialisations = 0;  //!< starts and restarts
};

//! Builds a world-frame observation from a detection relative to the MAV:
//! p_world = p_world_body + R_world_ground * p_rel_ground (horizontal part).
TargetObservation observation_from_relative(double stamp_s, int camera_id,
                                            const Eigen::Vector3d& p_rel_ground_m,
                                            const Eigen::Vector3d& p_world_body_m,
                                            const Eigen::Matrix3d& R_world_ground,
                                            double horizontal_distance_m,
                                            const TargetFilterParams& params);

//! The 2D constant-velocity target filter.
class TargetFilter {
 public:
  explicit TargetFilter(TargetFilterParams params) : params_(params) {}

  //! Fuses one observation.
  UpdateResult update(const TargetObservation& obs);
  //! Advances the filter to `t_s` (the 50 Hz control step) and returns the estimate.
  TargetEstimate step(double t_s);
  //! Estimate predicted to `t_s` without changing the filter.
  TargetEstimate estimate(double t_s) const;
  //! Forgets the target.
  void reset() { initialised_ = false; }
  //! Counters.
  const TargetFilterStats& stats() const { return stats_; }
  //! The turn-rate estimate, counter-clockwise positive [rad/s] (0 with constant velocity).
  double turn_rate_rad_s() const { return turn_rate_rad_s_; }

 private:
  void initialise(const TargetObservation& obs);
  bool timed_out(double t_s) const { return t_s - last_update_s_ > params_.timeout_s; }
  void predict(double dt_s);
  //! The mean `dt_s` ahead under the motion model: {position, velocity}.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> mean_ahead(double dt_s) const;
  void update_turn_rate();

  TargetFilterParams params_;
  std::array<ConstantVelocityAxis, 2> axes_;
  bool initialised_ = false;
  double t_s_ = 0;
  double last_update_s_ = 0;
  int consecutive_rejections_ = 0;
  TargetFilterStats stats_;
  double turn_rate_rad_s_ = 0;
  bool have_heading_ = false;
  double heading_rad_ = 0;
  double heading_stamp_s_ = 0;
};

}  // namespace autonomy::estimation
