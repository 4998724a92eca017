#include "rig/payload/gripper.hpp"

#include <algorithm>
#include <cmath>

namespace rig::payload {

using firmware_bridge::params::ParameterNode;

namespace {

Eigen::Vector3d to_eigen(const dReal* v) {
  return {v[0], v[1], v[2]};
}

// The magnet's ray starts this far inside its body, so a disk pressed slightly
// into the face (contact penetration) is still in front of the ray's origin.
constexpr double kRayBackoffM = 0.005;

}  // namespace

GripperParams GripperParams::load(const ParameterNode& root) {
  GripperParams p;
  const ParameterNode rod = root.child("rod");
  p.length_extended_m = rod.number("length_extended_m");
  p.length_shortest_m = rod.number("length_shortest_m", 0.0, p.length_extended_m);
  p.switch_shortening_m =
      rod.number("switch_shortening_m", 0.0, p.length_extended_m - p.length_shortest_m);
  p.rod_friction_n = rod.number("friction_n");
  p.tube_length_m = rod.number("tube_length_m");
  p.tube_radius_m = rod.number("tube_radius_m");
  p.ball_damping_n_m_s = root.child("ball_joint").number("damping_n_m_s_rad");
  const ParameterNode mass = root.child("mass");
  p.mass_total_kg = mass.number("total_kg");
  p.mass_moving_kg = mass.number("moving_kg", 0.0, 0.95 * p.mass_total_kg);
  const ParameterNode magnet = root.child("magnet");
  p.magnet_face_m = magnet.number("face_size_m");
  p.magnet_thickness_m = magnet.number("thickness_m");
  p.magnet_hold_force_n = magnet.number("hold_force_n");
  p.magnet_gap_scale_m = magnet.number("gap_scale_m");
  p.magnet_range_m = magnet.number("range_m");
  // The tube must clear the magnet body at the shortest rod, or the two would overlap.
  if (p.tube_length_m + p.magnet_thickness_m > p.length_shortest_m) {
    rod.fail("tube_length_m", "at most rod.length_shortest_m - magnet.thickness_m");
  }
  // Gravity must be able to extend the rod against the slide's friction (9 m/s^2:
  // a margin below g, which this file does not know).
  if (p.rod_friction_n >= p.mass_moving_kg * 9.0) {
    rod.fail("friction_n", "less than the moving part's weight (mass.moving_kg * g)");
  }
  return p;
}

double GripperParams::pull_force_n(double gap_m) const {
  if (gap_m >= magnet_range_m) return 0.0;
  const double x = 1.0 + std::max(0.0, gap_m) / magnet_gap_scale_m;
  return magnet_hold_force_n / (x * x);
}

Gripper::Gripper(world::World& world, dBodyID mav_body, const Eigen::Vector3d& pivot_p_body_m,
                 const GripperParams& params, const std::string& name,
                 std::optional<double> rod_length_m)
    : params_(params), mav_(mav_body) {
  slider_zero_length_m_ = std::clamp(rod_length_m.value_or(params_.length_extended_m),
                                     params_.length_shortest_m, params_.length_extended_m);
  actor_ = world.add_actor(this);
  dVector3 pivot;
  dBodyGetRelPointPos(mav_, pivot_p_body_m.x(), pivot_p_body_m.y(), pivot_p_body_m.z(), pivot);
  build_bodies(world, to_eigen(pivot), name);
  build_joints(world, to_eigen(pivot));
  rod_length_m_ = slider_zero_length_m_;
}

// Tube and rod hang along world -z with identity orientation: body z is the
// rod's axis, pointing up from the face toward the ball joint.
void Gripper::build_bodies(world::World& world, const Eigen::Vector3d& pivot_world_m,
                           const std::string& name) {
  const GripperParams& p = params_;
  const world::MaterialId metal = world.add_material({name + "/gripper", 0.4, false});
  tube_ = dBodyCreate(world.ode_world());
  dMass m;
  dMassSetCylinderTotal(&m, p.mass_total_kg - p.mass_moving_kg, 3, p.tube_radius_m,
                        p.tube_length_m);
  dBodySetMass(tube_, &m);
  const Eigen::Vector3d tube_centre =
      pivot_world_m - 0.5 * p.tube_length_m * Eigen::Vector3d::UnitZ();
  dBodySetPosition(tube_, tube_centre.x(), tube_centre.y(), tube_centre.z());
  dGeomID tube_geom = dCreateCylinder(world.ode_space(), p.tube_radius_m, p.tube_length_m);
  dGeomSetBody(tube_geom, tube_);
  world.add_geom(tube_geom, name + "/gripper_tube", metal, actor_);
  world.add_body(tube_, name + "/gripper_tube");

  // The moving part's mass sits in the magnet (the rod itself is light).
  rod_ = dBodyCreate(world.ode_world());
  dMassSetBoxTotal(&m, p.mass_moving_kg, p.magnet_face_m, p.magnet_face_m, p.magnet_thickness_m);
  dBodySetMass(rod_, &m);
  const Eigen::Vector3d magnet_centre =
      pivot_world_m -
      (slider_zero_length_m_ - 0.5 * p.magnet_thickness_m) * Eigen::Vector3d::UnitZ();
  dBodySetPosition(rod_, magnet_centre.x(), magnet_centre.y(), magnet_centre.z());
  dGeomID magnet =
      dCreateBox(world.ode_space(), p.magnet_face_m, p.magnet_face_m, p.magnet_thickness_m);
  dGeomSetBody(magnet, rod_);
  magnet_geom_ = world.add_geom(magnet, name + "/gripper_magnet", metal, actor_);
  world.add_body(rod_, name + "/gripper_rod");
}

void Gripper::build_joints(world::World& world, const Eigen::Vector3d& pivot_world_m) {
  ball_ = dJointCreateBall(world.ode_world(), nullptr);
  dJointAttach(ball_, mav_, tube_);
  dJointSetBallAnchor(ball_, pivot_world_m.x(), pivot_world_m.y(), pivot_world_m.z());
  // Damping: an angular motor driving the relative rate to zero with a torque
  // limit of c |w| per axis, recomputed every step (viscous, and unlike an
  // explicit torque it can never overshoot, whatever the tube's inertia).
  ball_damper_ = dJointCreateAMotor(world.ode_world(), nullptr);
  dJointAttach(ball_damper_, mav_, tube_);
  dJointSetAMotorMode(ball_damper_, dAMotorUser);
  dJointSetAMotorNumAxes(ball_damper_, 3);
  dJointSetAMotorAxis(ball_damper_, 0, 0, 1, 0, 0);  // world-fixed axes: the damping is isotropic
  dJointSetAMotorAxis(ball_damper_, 1, 0, 0, 1, 0);
  dJointSetAMotorAxis(ball_damper_, 2, 0, 0, 0, 1);
  // Slider: body 1 (rod) moves along the axis (down) relative to body 2 (tube):
  // the position grows as the rod extends; 0 at the construction length.
  slider_ = dJointCreateSlider(world.ode_world(), nullptr);
  dJointAttach(slider_, rod_, tube_);
  dJointSetSliderAxis(slider_, 0, 0, -1);
  dJointSetSliderParam(slider_, dParamLoStop, params_.length_shortest_m - slider_zero_length_m_);
  dJointSetSliderParam(slider_, dParamHiStop, params_.length_extended_m - slider_zero_length_m_);
  // Coulomb friction of the slide: a motor held at zero speed with a force limit.
  dJointSetSliderParam(slider_, dParamVel, 0.0);
  dJointSetSliderParam(slider_, dParamFMax, params_.rod_friction_n);
}

void Gripper::set_magnet_force_scale(double scale) {
  force_scale_ = std::clamp(scale, 0.0, 1.0);
}

void Gripper::before_step(world::World& world, double, double) {
  damp_ball_joint();
  magnet_force_n_ = 0.0;
  if (held_ != nullptr && (!magnet_on_ || hold_overloaded())) release();
  if (!magnet_on_) return;
  if (held_ == nullptr) try_hold(world);
  if (held_ == nullptr) pull(world);
}

void Gripper::damp_ball_joint() {
  const Eigen::Vector3d w_rel =
      to_eigen(dBodyGetAngularVel(tube_)) - to_eigen(dBodyGetAngularVel(mav_));
  const int fmax[3] = {dParamFMax1, dParamFMax2, dParamFMax3};
  const int vel[3] = {dParamVel1, dParamVel2, dParamVel3};
  for (int i = 0; i < 3; ++i) {
    dJointSetAMotorParam(ball_damper_, vel[i], 0.0);
    dJointSetAMotorParam(ball_damper_, fmax[i], params_.ball_damping_n_m_s * std::abs(w_rel[i]));
  }
}

// The last step's force of the hold on the held body, against the hold force.
bool Gripper::hold_overloaded() const {
  const Eigen::Vector3d f = to_eigen(hold_feedback_.f2);
  return f.norm() > force_scale_ * params_.magnet_hold_force_n;
}

// A firm hold begins when the face touches a ferromagnetic dynamic body (the
// contacts of the last collision pass).
void Gripper::try_hold(world::World& world) {
  for (const world::ContactPoint& c : world.contacts()) {
    if (c.geom_a != magnet_geom_ && c.geom_b != magnet_geom_) continue;
    const world::GeomId other = c.geom_a == magnet_geom_ ? c.geom_b : c.geom_a;
    if (!world.material(world.geom_material(other)).ferromagnetic) continue;
    dBodyID body = world.geom_body(other);
    if (body == nullptr || dBodyIsKinematic(body) != 0) continue;
    hold_ = dJointCreateFixed(world.ode_world(), nullptr);
    dJointAttach(hold_, rod_, body);
    dJointSetFixed(hold_);
    hold_feedback_ = dJointFeedback{};
    dJointSetFeedback(hold_, &hold_feedback_);
    held_ = body;
    held_body_id_ = world.body_id(body);
    return;
  }
}

void Gripper::release() {
  dJointDestroy(hold_);
  hold_ = nullptr;
  held_ = nullptr;
  held_body_id_.reset();
}

// Pull toward the nearest ferromagnetic geom in front of the face, along the
// rod axis; the reaction acts on that body when it is dynamic.
void Gripper::pull(const world::World& world) {
  const Eigen::Vector3d dir = rod_direction_world();
  const Eigen::Vector3d face = magnet_face_world_m();
  const auto hit = world.cast_ray_to_ferromagnetic(face - kRayBackoffM * dir, dir,
                                                   kRayBackoffM + params_.magnet_range_m);
  if (!hit) return;
  const double gap_m = std::max(0.0, hit->distance_m - kRayBackoffM);
  const double force = force_scale_ * params_.pull_force_n(gap_m);
  if (force <= 0.0) return;
  magnet_force_n_ = force;
  const Eigen::Vector3d f = force * dir;
  dBodyAddForceAtPos(rod_, f.x(), f.y(), f.z(), face.x(), face.y(), face.z());
  if (hit->body != nullptr && dBodyIsKinematic(hit->body) == 0) {
    const Eigen::Vector3d& q = hit->p_world_m;
    dBodyAddForceAtPos(hit->body, -f.x(), -f.y(), -f.z(), q.x(), q.y(), q.z());
  }
}

void Gripper::after_step(world::World&, double) {
  rod_length_m_ = slider_zero_length_m_ + dJointGetSliderPosition(slider_);
  rod_switch_closed_ = params_.length_extended_m - rod_length_m_ > params_.switch_shortening_m;
}

Eigen::Vector3d Gripper::rod_direction_world() const {
  dVector3 d;
  dBodyVectorToWorld(rod_, 0, 0, -1, d);
  return to_eigen(d);
}

Eigen::Vector3d Gripper::magnet_face_world_m() const {
  dVector3 p;
  dBodyGetRelPointPos(rod_, 0, 0, -0.5 * params_.magnet_thickness_m, p);
  return to_eigen(p);
}

Eigen::Vector3d Gripper::pivot_world_m() const {
  dVector3 p;
  dJointGetBallAnchor(ball_, p);
  return to_eigen(p);
}

double Gripper::mass_kg() const {
  dMass a;
  dMass b;
  dBodyGetMass(tube_, &a);
  dBodyGetMass(rod_, &b);
  return a.mass + b.mass;
}

void Gripper::append_truth(world::TruthFrame& frame) const {
  frame.switches.push_back({actor_, 0, rod_switch_closed_});
  frame.signals.push_back({actor_, "rod_length_m", rod_length_m_});
  frame.signals.push_back({actor_, "magnet_on", magnet_on_ ? 1.0 : 0.0});
  frame.signals.push_back({actor_, "magnet_force_n", magnet_force_n_});
  frame.signals.push_back(
      {actor_, "held_body", held_body_id_ ? static_cast<double>(*held_body_id_) : -1.0});
}

}  // namespace rig::payload
