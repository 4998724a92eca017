#pragma once
// The picking MAV's downward LIDAR-Lite v3 in the world: the beam is an ODE ray
// from the sensor's mount on the MAV body (so the MAV's attitude tilts it)
// against every geom but the MAV's own; the nearest hit within the datasheet's
// range is the true range fed to the error model (rig/sensors/lidar_lite.hpp),
// no hit is no return. Sampled at the sensor's repetition rate inside the
// physics step, so a run reads the latest sample each control period.
//
// Example:
//   LidarRangeFinder lidar(world, mav.ode_body(),
//                          LidarMount::load(payload_file.child("lidar")),
//                          sensors::LidarLiteParams::load(lidar_file), seed);
//   world.step_until(1.0);
//   if (lidar.take_fresh()) use(lidar.latest());  // distance_cm, status
// Parameters: models/vehicles/picking_payload.yaml (mount, rate),
// models/sensors/lidar_lite_v3.yaml (errors).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/sensors/lidar_lite.hpp"
#include "rig/world/world.hpp"

namespace rig::payload {

//! Where the sensor sits on the MAV and how often it measures.
struct LidarMount {
  Eigen::Vector3d p_body_m = Eigen::Vector3d::Zero();    //!< beam origin [m, body FLU]
  Eigen::Vector3d dir_body = -Eigen::Vector3d::UnitZ();  //!< beam direction (unit, body FLU)
  double sample_rate_hz = 50.0;                          //!< measurements per second [Hz]
  //! Reads the `lidar` map of models/vehicles/picking_payload.yaml.
  static LidarMount load(const firmware_bridge::params::ParameterNode& node);
};

//! The beam of a LIDAR mounted on `body` cast into `world` up to `max_range_m`,
//! skipping the geoms of `body` and of `also_ignore`. Empty when nothing is hit.
std::optional<world::RayHit> cast_mounted_beam(const world::World& world, dBodyID body,
                                               const LidarMount& mount, double max_range_m,
                                               const std::vector<dBodyID>& also_ignore = {});

class LidarRangeFinder : public world::Actor {
 public:
  //! Mounts the sensor on `mav_body` (already in `world`) and registers the actor.
  LidarRangeFinder(world::World& world, dBodyID mav_body, const LidarMount& mount,
                   const sensors::LidarLiteParams& params, std::uint64_t seed);

  void before_step(world::World& world, double t_s, double h_s) override;
  void after_step(world::World& world, double t_s) override;
  void append_truth(world::TruthFrame& frame) const override;

  //! The latest measurement (distance register and status).
  const sensors::LidarSample& latest() const { return latest_; }
  //! True range of the latest measurement [m] (empty: nothing within range).
  const std::optional<double>& true_range_m() const { return true_range_m_; }
  //! Time of the latest measurement [s].
  double latest_t_s() const { return latest_t_s_; }
  //! True once per new measurement since the previous call (the payload node's
  //! `lidar_fresh`).
  bool take_fresh();
  //! Measurements taken.
  std::int64_t samples() const { return samples_; }
  //! Also skip `body`'s geoms (e.g. a part of the MAV that is its own ODE body).
  void ignore_body(dBodyID body) { also_ignore_.push_back(body); }
  //! The error model, for its fault hooks (sunlight, forced no return).
  sensors::LidarLiteModel& model() { return model_; }
  const LidarMount& mount() const { return mount_; }
  world::ActorId actor() const { return actor_; }

 private:
  void measure(const world::World& world, double t_s);

  LidarMount mount_;
  double max_range_m_;
  sensors::LidarLiteModel model_;
  dBodyID mav_body_;
  std::vector<dBodyID> also_ignore_;
  world::ActorId actor_ = -1;
  int divider_ = 1;  // physics steps per measurement
  double period_s_ = 0.0;
  std::int64_t steps_ = 0;
  std::int64_t samples_ = 0;
  sensors::LidarSample latest_{};
  std::optional<double> true_range_m_;
  double latest_t_s_ = 0.0;
  bool fresh_ = false;
};

}  // namespace rig::payload
