#pragma once
// The MBZIRC 2017 Challenge 1 vehicle: a kinematic ODE body (chassis and a
// ferromagnetic landing platform) that follows the figure-eight track at the
// scheduled speed. Its pose and velocity are set before every step, so a MAV on
// the platform is carried through ODE contact, friction and the foot magnets.
// Loaded from models/arenas/mbzirc2017.yaml.

#include <cstdint>
#include <optional>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/world/figure_eight_track.hpp"
#include "rig/world/speed_schedule.hpp"
#include "rig/world/world.hpp"

namespace rig::world {

//! The vehicle, its platform and its route.
struct LandingVehicleParams {
  FigureEightGeometry track;                          //!< figure-eight geometry
  std::vector<double> start_times_s;                  //!< schedule interval starts [s]
  std::vector<double> speeds_m_s;                     //!< schedule speeds [m/s]
  double acceleration_limit_m_s2 = 0.5;               //!< ramp between speeds [m/s^2]
  double platform_top_height_m = 1.7;                 //!< landing surface above ground [m]
  Eigen::Vector3d platform_box_m = {1.5, 1.5, 0.04};  //!< platform length, width, thickness [m]
  double platform_friction_mu = 0.6;                  //!< platform friction
  bool platform_ferromagnetic = true;                 //!< platform attracts magnets
  double pattern_outer_diameter_m = 1.3;              //!< landing pattern circle diameter [m]
  double pattern_line_width_m = 0.05;                 //!< pattern line width [m]
  Eigen::Vector3d chassis_box_m = {3.0, 1.4, 1.2};    //!< chassis length, width, height [m]
};

//! The arena file: extent, ground and the landing vehicle.
struct ArenaParams {
  double length_x_m = 90.0;              //!< field extent along x [m]
  double width_y_m = 60.0;               //!< field extent along y [m]
  double ground_friction_mu = 0.6;       //!< ground friction
  LandingVehicleParams landing_vehicle;  //!< Challenge 1 vehicle

  //! Reads an arena file root.
  static ArenaParams load(const firmware_bridge::params::ParameterNode& root);
  //! Loads `models/arenas/<name>.yaml` below `models_dir`.
  static ArenaParams load_named(const std::string& models_dir, const std::string& name);
};

//! Gives the world's ground the arena's friction.
void apply_arena_ground(World& world, const ArenaParams& arena);

class LandingVehicle : public Actor {
 public:
  //! Adds the vehicle to `world`. Without `start_s_m` the start position along the
  //! track is drawn from the world's seed.
  LandingVehicle(World& world, const LandingVehicleParams& params,
                 std::optional<double> start_s_m = std::nullopt);

  void before_step(World& world, double t_s, double h_s) override;
  void after_step(World& world, double t_s) override;
  void append_truth(TruthFrame& frame) const override;

  //! Arc length along the track at time `t_s` [m] (not wrapped).
  double track_s_m(double t_s) const { return start_s_m_ + schedule_.distance_m(t_s); }
  //! Track pose at time `t_s`.
  TrackPose pose_at(double t_s) const { return track_.pose_at(track_s_m(t_s)); }
  //! Centre of the landing surface at time `t_s` [m, world frame].
  Eigen::Vector3d platform_top_world_m(double t_s) const;

  const FigureEightTrack& track() const { return track_; }
  const SpeedSchedule& schedule() const { return schedule_; }
  double start_s_m() const { return start_s_m_; }
  BodyId body() const { return body_id_; }
  GeomId platform_geom() const { return platform_geom_; }
  GeomId chassis_geom() const { return chassis_geom_; }
  ActorId actor() const { return actor_; }
  const LandingVehicleParams& params() const { return params_; }

 private:
  void place(double t_s);

  LandingVehicleParams params_;
  FigureEightTrack track_;
  SpeedSchedule schedule_;
  double start_s_m_ = 0.0;
  dBodyID body_ = nullptr;
  BodyId body_id_ = -1;
  GeomId platform_geom_ = -1;
  GeomId chassis_geom_ = -1;
  ActorId actor_ = -1;
  double last_t_s_ = 0.0;
};

}  // namespace rig::world
