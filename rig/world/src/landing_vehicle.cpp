#include "rig/world/landing_vehicle.hpp"

#include <cmath>
#include <filesystem>
#include <random>

namespace rig::world {

using firmware_bridge::params::ParameterNode;

namespace {
constexpr std::uint64_t kStartSalt = 0x4c414e44ULL;  // "LAND"
}  // namespace

ArenaParams ArenaParams::load(const ParameterNode& root) {
  ArenaParams a;
  const ParameterNode arena = root.child("arena");
  a.length_x_m = arena.number("length_x_m");
  a.width_y_m = arena.number("width_y_m");
  a.ground_friction_mu = arena.number("ground_friction_mu");
  LandingVehicleParams& v = a.landing_vehicle;
  const ParameterNode track = root.child("track");
  v.track.circle_radius_m = track.number("circle_radius_m");
  v.track.centre_distance_m = track.number("centre_distance_m");
  const auto c = track.numbers("centre_world_m", 2);
  v.track.centre_world_m = {c[0], c[1]};
  v.track.orientation_rad = track.number("orientation_rad");
  if (!(v.track.centre_distance_m > 2.0 * v.track.circle_radius_m)) {
    track.fail("centre_distance_m", "more than twice circle_radius_m");
  }
  const ParameterNode sched = root.child("speed_schedule");
  v.start_times_s = sched.numbers("start_times_s");
  v.speeds_m_s = sched.numbers("speeds_m_s", v.start_times_s.size());
  v.acceleration_limit_m_s2 = sched.number("acceleration_limit_m_s2");
  if (v.start_times_s.empty() || v.start_times_s.front() != 0.0) {
    sched.fail("start_times_s", "a non-empty ascending list starting at 0");
  }
  const ParameterNode plat = root.child("platform");
  v.platform_top_height_m = plat.number("top_height_m");
  v.platform_box_m = {plat.number("length_m"), plat.number("width_m"), plat.number("thickness_m")};
  v.platform_friction_mu = plat.number("friction_mu");
  v.platform_ferromagnetic = plat.boolean("ferromagnetic");
  v.pattern_outer_diameter_m = plat.number("pattern_outer_diameter_m");
  v.pattern_line_width_m = plat.number("pattern_line_width_m");
  const ParameterNode ch = root.child("chassis");
  v.chassis_box_m = {ch.number("length_m"), ch.number("width_m"), ch.number("height_m")};
  if (v.chassis_box_m.z() > v.platform_top_height_m - v.platform_box_m.z()) {
    ch.fail("height_m", "at most platform.top_height_m - platform.thickness_m");
  }
  return a;
}

ArenaParams ArenaParams::load_named(const std::string& models_dir, const std::string& name) {
  return load(
      ParameterNode::load_file(std::filesystem::path(models_dir) / "arenas" / (name + ".yaml")));
}

void apply_arena_ground(World& world, const ArenaParams& arena) {
  const MaterialId m = world.add_material({"arena_ground", arena.ground_friction_mu, false});
  world.set_geom_material(world.ground_geom(), m);
}

LandingVehicle::LandingVehicle(World& world, const LandingVehicleParams& params,
                               std::optional<double> start_s_m)
    : params_(params),
      track_(params.track),
      schedule_(params.start_times_s, params.speeds_m_s, params.acceleration_limit_m_s2) {
  if (start_s_m) {
    start_s_m_ = *start_s_m;
  } else {
    std::mt19937_64 rng(world.derive_seed(kStartSalt));
    start_s_m_ = std::uniform_real_distribution<double>(0.0, track_.length_m())(rng);
  }
  body_ = dBodyCreate(world.ode_world());
  dBodySetKinematic(body_);
  actor_ = world.add_actor(this);
  body_id_ = world.add_body(body_, "landing_vehicle");
  const MaterialId plate = world.add_material(
      {"platform", params_.platform_friction_mu, params_.platform_ferromagnetic});
  const MaterialId body_paint =
      world.add_material({"chassis", params_.platform_friction_mu, false});
  const Eigen::Vector3d& pb = params_.platform_box_m;
  dGeomID platform = dCreateBox(world.ode_space(), pb.x(), pb.y(), pb.z());
  dGeomSetBody(platform, body_);
  dGeomSetOffsetPosition(platform, 0, 0, params_.platform_top_height_m - 0.5 * pb.z());
  platform_geom_ = world.add_geom(platform, "platform", plate, actor_);
  const Eigen::Vector3d& cb = params_.chassis_box_m;
  dGeomID chassis = dCreateBox(world.ode_space(), cb.x(), cb.y(), cb.z());
  dGeomSetBody(chassis, body_);
  dGeomSetOffsetPosition(chassis, 0, 0, 0.5 * cb.z());
  chassis_geom_ = world.add_geom(chassis, "chassis", body_paint, actor_);
  place(world.time_s());
}

void LandingVehicle::place(double t_s) {
  const TrackPose p = pose_at(t_s);
  const double v = schedule_.speed_m_s(t_s);
  dBodySetPosition(body_, p.p_world_m.x(), p.p_world_m.y(), 0.0);
  const dReal q[4] = {std::cos(0.5 * p.heading_rad), 0, 0, std::sin(0.5 * p.heading_rad)};
  dBodySetQuaternion(body_, q);
  dBodySetLinearVel(body_, v * std::cos(p.heading_rad), v * std::sin(p.heading_rad), 0.0);
  dBodySetAngularVel(body_, 0, 0, v * p.curvature_1_m);
  last_t_s_ = t_s;
}

// The body's origin is on the ground below the platform centre; the pose is
// exact at each step's start and ODE carries it through the step with the
// velocity set here.
void LandingVehicle::before_step(World&, double t_s, double) {
  place(t_s);
}

void LandingVehicle::after_step(World&, double) {}

void LandingVehicle::append_truth(TruthFrame& frame) const {
  frame.signals.push_back({actor_, "track_s_m", track_s_m(last_t_s_)});
  frame.signals.push_back({actor_, "speed_m_s", schedule_.speed_m_s(last_t_s_)});
}

Eigen::Vector3d LandingVehicle::platform_top_world_m(double t_s) const {
  const TrackPose p = pose_at(t_s);
  return {p.p_world_m.x(), p.p_world_m.y(), params_.platform_top_height_m};
}

}  // namespace rig::world
