#include "rig/vehicle/matrice100.hpp"

#include <algorithm>
#include <cmath>

namespace rig::vehicle {

namespace {
Matrice100Params with_gravity(Matrice100Params p, double g) {
  p.gravity_m_s2 = g;
  return p;
}
}  // namespace

Matrice100::Matrice100(world::World& world, const Matrice100Params& params, const std::string& name,
                       const Eigen::Vector3d& p_world_m, double yaw_rad)
    : params_(with_gravity(params, world.params().gravity_m_s2)),
      mixer_(params_.rotors, params_.airframe.wheelbase_m),
      motors_(params_.rotors),
      battery_(params_.battery, params_.rotors),
      fc_(params_.flight_controller, params_.airframe, mixer_, params_.gravity_m_s2) {
  const double rate_ratio =
      1.0 / (params_.flight_controller.control_rate_hz * world.params().step_s);
  control_divider_ = std::max(1, static_cast<int>(std::lround(rate_ratio)));
  body_ = dBodyCreate(world.ode_world());
  dBodySetPosition(body_, p_world_m.x(), p_world_m.y(), p_world_m.z());
  const dReal q[4] = {std::cos(0.5 * yaw_rad), 0, 0, std::sin(0.5 * yaw_rad)};
  dBodySetQuaternion(body_, q);
  dBodySetGyroscopicMode(body_, 1);
  set_mass();
  const dReal* v = dBodyGetLinearVel(body_);
  last_v_world_m_s_ = {v[0], v[1], v[2]};
  actor_ = world.add_actor(this);
  body_id_ = world.add_body(body_, name, params_.airframe.drag_area_m2);
  const world::MaterialId frame_mat =
      world.add_material({name + "/frame", params_.airframe.frame_friction_mu, false});
  const world::MaterialId foam =
      world.add_material({name + "/foam", params_.feet.friction_mu, false});
  const Eigen::Vector3d& bb = params_.airframe.body_box_m;
  dGeomID frame = dCreateBox(world.ode_space(), bb.x(), bb.y(), bb.z());
  dGeomSetBody(frame, body_);
  frame_geom_ = world.add_geom(frame, name + "/frame", frame_mat, actor_);
  const Eigen::Vector3d& pad = params_.feet.pad_box_m;
  for (std::size_t i = 0; i < 4; ++i) {
    dGeomID g = dCreateBox(world.ode_space(), pad.x(), pad.y(), pad.z());
    dGeomSetBody(g, body_);
    const Eigen::Vector3d& f = params_.feet.positions_body_m[i];
    dGeomSetOffsetPosition(g, f.x(), f.y(), f.z());
    foot_geoms_[i] = g;
    feet_[i] = world.add_geom(g, name + "/foot" + std::to_string(i), foam, actor_);
  }
}

void Matrice100::set_mass() {
  const AirframeParams& a = params_.airframe;
  mass_kg_ = a.mass_kg + payload_kg_;
  const Eigen::Vector3d& r = payload_p_body_m_;
  // Point mass about the origin: m (|r|^2 I - r r^T).
  const Eigen::Matrix3d extra =
      payload_kg_ * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
  dMass m;
  dMassSetParameters(&m, mass_kg_, 0, 0, 0, a.inertia_kg_m2.x() + extra(0, 0),
                     a.inertia_kg_m2.y() + extra(1, 1), a.inertia_kg_m2.z() + extra(2, 2),
                     extra(0, 1), extra(0, 2), extra(1, 2));
  dBodySetMass(body_, &m);
}

void Matrice100::set_payload(double mass_kg, const Eigen::Vector3d& p_body_m) {
  payload_kg_ = std::max(0.0, mass_kg);
  payload_p_body_m_ = p_body_m;
  set_mass();
}

VehicleState Matrice100::state() const {
  const dReal* p = dBodyGetPosition(body_);
  const dReal* q = dBodyGetQuaternion(body_);
  const dReal* v = dBodyGetLinearVel(body_);
  const dReal* w = dBodyGetAngularVel(body_);
  VehicleState s;
  s.p_world_m = {p[0], p[1], p[2]};
  s.q_world_body = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  s.v_world_m_s = {v[0], v[1], v[2]};
  s.w_body_rad_s = s.q_world_body.conjugate() * Eigen::Vector3d(w[0], w[1], w[2]);
  return s;
}

double Matrice100::rotor_thrust_n(int i) const {
  const auto k = static_cast<std::size_t>(i);
  return rotor_thrust_scale_.at(k) * mixer_.thrust_n(motors_.omega_rad_s().at(k));
}

void Matrice100::set_rotor_thrust_scale(int i, double scale) {
  rotor_thrust_scale_.at(static_cast<std::size_t>(i)) = std::clamp(scale, 0.0, 1.0);
}

void Matrice100::set_magnet_force_scale(double scale) {
  magnet_force_scale_ = std::clamp(scale, 0.0, 1.0);
}

void Matrice100::before_step(world::World& world, double t_s, double h_s) {
  if (step_count_ % control_divider_ == 0) {
    const VehicleState truth = state();
    omega_cmd_ = fc_.update(state_estimate_ ? state_estimate_(truth) : truth, t_s);
  }
  ++step_count_;
  motors_.step(omega_cmd_, h_s);
  battery_.step(motors_.omega_rad_s(), h_s);
  apply_rotor_forces();
  apply_magnets(world);
}

void Matrice100::apply_rotor_forces() {
  const auto& pos = mixer_.positions_body_m();
  const auto& omega = motors_.omega_rad_s();
  double torque_z = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const double t = rotor_thrust_scale_[i] * mixer_.thrust_n(omega[i]);
    dBodyAddRelForceAtRelPos(body_, 0, 0, t, pos[i].x(), pos[i].y(), pos[i].z());
    torque_z -= rotor_thrust_scale_[i] * params_.rotors.spin_directions[i] *
                params_.rotors.torque_coefficient * omega[i] * omega[i];
  }
  dBodyAddRelTorque(body_, 0, 0, torque_z);
}

// Each magnet pulls its foot along the body's -z toward a ferromagnetic surface
// below the pad: F = F_foot (1 - gap/range)^2 for gap < range.
void Matrice100::apply_magnets(const world::World& world) {
  magnet_force_n_.fill(0.0);
  if (!magnets_on_) return;
  const FeetParams& f = params_.feet;
  const double half = 0.5 * f.pad_box_m.z();
  const double per_foot = magnet_force_scale_ * f.magnet_force_total_n / 4.0;
  dVector3 down;
  dBodyVectorToWorld(body_, 0, 0, -1, down);
  const Eigen::Vector3d dir(down[0], down[1], down[2]);
  for (std::size_t i = 0; i < 4; ++i) {
    const dReal* c = dGeomGetPosition(foot_geoms_[i]);
    const Eigen::Vector3d centre(c[0], c[1], c[2]);
    const auto hit = world.cast_ray_to_ferromagnetic(centre, dir, half + f.magnet_range_m);
    if (!hit) continue;
    const double gap = std::max(0.0, hit->distance_m - half);
    if (gap >= f.magnet_range_m) continue;
    const double k = 1.0 - gap / f.magnet_range_m;
    const double force = per_foot * k * k;
    magnet_force_n_[i] = force;
    const Eigen::Vector3d fv = force * dir;
    dBodyAddForceAtPos(body_, fv.x(), fv.y(), fv.z(), centre.x(), centre.y(), centre.z());
    if (hit->body != nullptr && dBodyIsKinematic(hit->body) == 0) {
      dBodyAddForceAtPos(hit->body, -fv.x(), -fv.y(), -fv.z(), centre.x(), centre.y(), centre.z());
    }
  }
}

// A switch lever sits in the pad's bottom face; it closes when the surface of a
// contact of its foot lies within the switch travel of it (so a tilted foot
// closes one switch and not the other).
void Matrice100::update_switches(const world::World& world) {
  switches_.fill(false);
  const FeetParams& f = params_.feet;
  for (const world::ContactPoint& c : world.contacts()) {
    for (std::size_t i = 0; i < 4; ++i) {
      if (c.geom_a != feet_[i] && c.geom_b != feet_[i]) continue;
      for (std::size_t k = 0; k < 2; ++k) {
        const Eigen::Vector2d& o = f.switch_offsets_m[k];
        dVector3 s;
        dGeomGetRelPointPos(foot_geoms_[i], o.x(), o.y(), -0.5 * f.pad_box_m.z(), s);
        // Contact plane through the contact point, at the surface (depth moves it out).
        const Eigen::Vector3d sw(s[0], s[1], s[2]);
        const double distance = std::abs(c.n_world.dot(sw - c.p_world_m)) - c.depth_m;
        if (distance <= f.switch_travel_m) switches_[2 * i + k] = true;
      }
    }
  }
}

void Matrice100::after_step(world::World& world, double t_s) {
  update_switches(world);
  const dReal* v = dBodyGetLinearVel(body_);
  const Eigen::Vector3d v_now(v[0], v[1], v[2]);
  accel_world_m_s2_ = (v_now - last_v_world_m_s_) / world.params().step_s;
  last_v_world_m_s_ = v_now;
  last_t_s_ = t_s;
}

double Matrice100::standing_height_m(const Matrice100Params& params) {
  double lowest = 0.0;
  for (const Eigen::Vector3d& f : params.feet.positions_body_m) {
    lowest = std::min(lowest, f.z() - 0.5 * params.feet.pad_box_m.z());
  }
  return -lowest;
}

void Matrice100::append_truth(world::TruthFrame& frame) const {
  for (int i = 0; i < kSwitches; ++i) {
    frame.switches.push_back({actor_, i, switches_[static_cast<std::size_t>(i)]});
  }
  static constexpr const char* kOmega[4] = {"rotor0_omega_rad_s", "rotor1_omega_rad_s",
                                            "rotor2_omega_rad_s", "rotor3_omega_rad_s"};
  for (std::size_t i = 0; i < 4; ++i) {
    frame.signals.push_back({actor_, kOmega[i], motors_.omega_rad_s()[i]});
  }
  frame.signals.push_back({actor_, "flight_status", static_cast<double>(fc_.status())});
  frame.signals.push_back({actor_, "motors_on", fc_.motors_are_on() ? 1.0 : 0.0});
  frame.signals.push_back({actor_, "battery_soc", battery_.state_of_charge()});
  frame.signals.push_back({actor_, "battery_voltage_v", battery_.voltage_v()});
  frame.signals.push_back({actor_, "magnets_on", magnets_on_ ? 1.0 : 0.0});
  double magnet = 0.0;
  for (double m : magnet_force_n_) magnet += m;
  frame.signals.push_back({actor_, "magnet_force_n", magnet});
}

}  // namespace rig::vehicle
