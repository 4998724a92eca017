#include "rig/payload/lidar_rangefinder.hpp"

#include <algorithm>
#include <cmath>

#include "firmware_bridge/params/eigen_values.hpp"

namespace rig::payload {

using firmware_bridge::params::ParameterNode;
using firmware_bridge::params::vector3;

LidarMount LidarMount::load(const ParameterNode& node) {
  LidarMount m;
  m.p_body_m = vector3(node, "p_body_m");
  const Eigen::Vector3d dir = vector3(node, "direction_body");
  if (!(dir.norm() > 1e-6)) node.fail("direction_body", "a non-zero direction");
  m.dir_body = dir.normalized();
  m.sample_rate_hz = node.number("sample_rate_hz", 0.1, 10000.0);
  return m;
}

std::optional<world::RayHit> cast_mounted_beam(const world::World& world, dBodyID body,
                                               const LidarMount& mount, double max_range_m,
                                               const std::vector<dBodyID>& also_ignore) {
  dVector3 origin;
  dVector3 dir;
  dBodyGetRelPointPos(body, mount.p_body_m.x(), mount.p_body_m.y(), mount.p_body_m.z(), origin);
  dBodyVectorToWorld(body, mount.dir_body.x(), mount.dir_body.y(), mount.dir_body.z(), dir);
  std::vector<dBodyID> ignore = also_ignore;
  ignore.push_back(body);
  return world.cast_ray(Eigen::Vector3d(origin[0], origin[1], origin[2]),
                        Eigen::Vector3d(dir[0], dir[1], dir[2]).normalized(), max_range_m, ignore);
}

LidarRangeFinder::LidarRangeFinder(world::World& world, dBodyID mav_body, const LidarMount& mount,
                                   const sensors::LidarLiteParams& params, std::uint64_t seed)
    : mount_(mount), max_range_m_(params.max_range_m), model_(params, seed), mav_body_(mav_body) {
  const double steps_per_sample = 1.0 / (mount_.sample_rate_hz * world.params().step_s);
  divider_ = std::max(1, static_cast<int>(std::lround(steps_per_sample)));
  period_s_ = divider_ * world.params().step_s;
  actor_ = world.add_actor(this);
}

void LidarRangeFinder::before_step(world::World&, double, double) {}

// Measures on whole multiples of the sample period, after the step, so the
// beam sees the poses the truth frame of that step reports.
void LidarRangeFinder::after_step(world::World& world, double t_s) {
  ++steps_;
  if (steps_ % divider_ == 0) measure(world, t_s);
}

void LidarRangeFinder::measure(const world::World& world, double t_s) {
  const auto hit = cast_mounted_beam(world, mav_body_, mount_, max_range_m_, also_ignore_);
  true_range_m_.reset();
  if (hit) true_range_m_ = hit->distance_m;
  // The sunlight fault keys on the sensor's height above the ground plane (z = 0).
  dVector3 p;
  dBodyGetRelPointPos(mav_body_, mount_.p_body_m.x(), mount_.p_body_m.y(), mount_.p_body_m.z(), p);
  latest_ = model_.measure(period_s_, true_range_m_, p[2]);
  latest_t_s_ = t_s;
  fresh_ = true;
  ++samples_;
}

bool LidarRangeFinder::take_fresh() {
  const bool was = fresh_;
  fresh_ = false;
  return was;
}

void LidarRangeFinder::append_truth(world::TruthFrame& frame) const {
  // -1: no target within range.
  frame.signals.push_back({actor_, "lidar_true_range_m", true_range_m_.value_or(-1.0)});
  frame.signals.push_back({actor_, "lidar_distance_cm", static_cast<double>(latest_.distance_cm)});
  frame.signals.push_back(
      {actor_, "lidar_no_return", latest_.status == sensors::LidarReturn::kNoReturn ? 1.0 : 0.0});
}

}  // namespace rig::payload
