#include "rig/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

namespace rig::world {

namespace {

// splitmix64: decorrelates the seeds of the sub-models derived from one scenario seed.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

constexpr std::uint64_t kWindSalt = 0x57494e44ULL;  // "WIND"
constexpr std::uint64_t kOdeSalt = 0x4f4445ULL;     // "ODE"

void* geom_data(GeomId id) {
  return reinterpret_cast<void*>(static_cast<std::intptr_t>(id) + 1);  // 0 means unregistered
}

GeomId geom_id(dGeomID geom) {
  return static_cast<GeomId>(reinterpret_cast<std::intptr_t>(dGeomGetData(geom)) - 1);
}

bool is_dynamic(dBodyID body) {
  return body != nullptr && dBodyIsKinematic(body) == 0;
}

// One ray query's state for World::ray_callback.
struct RayQuery {
  dGeomID ray;
  Eigen::Vector3d dir_world;
  std::span<const dBodyID> ignore_bodies;
  std::optional<RayHit> best;
};

RayHit make_hit(GeomId id, dGeomID geom, const dContactGeom& cg, const Eigen::Vector3d& dir) {
  RayHit h{id, cg.depth, dGeomGetBody(geom), Eigen::Vector3d(cg.pos[0], cg.pos[1], cg.pos[2]),
           Eigen::Vector3d(cg.normal[0], cg.normal[1], cg.normal[2])};
  // ODE's sign of a ray contact's normal differs between colliders; face the ray.
  if (h.n_world.dot(dir) > 0.0) h.n_world = -h.n_world;
  return h;
}

bool finite(const dReal* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

void ensure_ode_initialised() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  thread_local bool thread_ready = false;
  if (!thread_ready) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    thread_ready = true;
  }
}

World::World(const WorldParams& params, std::uint64_t seed)
    : params_(params),
      seed_(seed),
      ode_rand_state_(static_cast<unsigned long>(mix(seed ^ kOdeSalt))),
      wind_(params.wind, mix(seed ^ kWindSalt)) {
  ensure_ode_initialised();
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, -params_.gravity_m_s2);
  dWorldSetQuickStepNumIterations(world_, params_.quickstep_iterations);
  dWorldSetContactSurfaceLayer(world_, params_.contact_surface_layer_m);
  dWorldSetAutoDisableFlag(world_, 0);
  // A simple space: with a few dozen geoms its all-pairs AABB test is cheaper than
  // the hash space, which allocates its table on every collide.
  space_ = dSimpleSpaceCreate(nullptr);
  contact_group_ = dJointGroupCreate(0);
  ray_ = dCreateRay(nullptr, 1.0);
  // Spring-damper contacts: ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd).
  const double hk = params_.step_s * params_.contact_stiffness_n_m;
  contact_erp_ = hk / (hk + params_.contact_damping_n_s_m);
  contact_cfm_ = 1.0 / (hk + params_.contact_damping_n_s_m);
  scratch_.resize(static_cast<std::size_t>(params_.max_contacts_per_pair));
  ground_material_ = add_material({"ground", params_.ground_friction_mu, false});
  ground_geom_ = add_geom(dCreatePlane(space_, 0, 0, 1, 0), "ground", ground_material_, -1);
}

World::~World() {
  dGeomDestroy(ray_);
  dJointGroupDestroy(contact_group_);
  dSpaceDestroy(space_);  // destroys the geoms it holds
  dWorldDestroy(world_);
}

std::uint64_t World::derive_seed(std::uint64_t salt) const {
  return mix(seed_ ^ mix(salt));
}

std::uint64_t World::derive_seed(std::string_view name) const {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a, 64 bit
  for (const char c : name) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 0x100000001b3ULL;
  }
  return derive_seed(h);
}

MaterialId World::add_material(const Material& material) {
  materials_.push_back(material);
  return static_cast<MaterialId>(materials_.size() - 1);
}

GeomId World::add_geom(dGeomID geom, const std::string& name, MaterialId material, ActorId owner) {
  const auto id = static_cast<GeomId>(geoms_.size());
  geoms_.push_back({geom, name, material, owner});
  dGeomSetData(geom, geom_data(id));
  if (materials_.at(static_cast<std::size_t>(material)).ferromagnetic) {
    ferromagnetic_geoms_.push_back(id);
  }
  return id;
}

void World::set_geom_material(GeomId id, MaterialId material) {
  geoms_.at(static_cast<std::size_t>(id)).material = material;
  ferromagnetic_geoms_.clear();
  for (std::size_t i = 0; i < geoms_.size(); ++i) {
    if (materials_[static_cast<std::size_t>(geoms_[i].material)].ferromagnetic) {
      ferromagnetic_geoms_.push_back(static_cast<GeomId>(i));
    }
  }
}

BodyId World::add_body(dBodyID body, const std::string& name,
                       const Eigen::Vector3d& drag_area_body_m2) {
  bodies_.push_back({body, name, drag_area_body_m2});
  return static_cast<BodyId>(bodies_.size() - 1);
}

std::optional<BodyId> World::body_id(dBodyID body) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].body == body) return static_cast<BodyId>(i);
  }
  return std::nullopt;
}

void World::set_body_drag(BodyId id, const Eigen::Vector3d& drag_area_body_m2) {
  bodies_.at(static_cast<std::size_t>(id)).drag_area_body_m2 = drag_area_body_m2;
}

ActorId World::add_actor(Actor* actor) {
  actors_.push_back(actor);
  return static_cast<ActorId>(actors_.size() - 1);
}

void World::set_truth_callback(std::function<void(const TruthFrame&)> callback) {
  truth_callback_ = std::move(callback);
}

void World::step() {
  ensure_ode_initialised();
  // ODE's generator is global: give this world its own sequence for the step.
  dRandSetSeed(ode_rand_state_);
  const double h = params_.step_s;
  const double t = time_s();
  for (Actor* a : actors_) a->before_step(*this, t, h);
  wind_.step(h);
  apply_drag();
  contacts_.clear();
  dSpaceCollide(space_, this, &World::near_callback);
  dWorldQuickStep(world_, h);
  dJointGroupEmpty(contact_group_);
  ode_rand_state_ = dRandGetSeed();
  ++steps_;
  guard_finite();
  for (Actor* a : actors_) a->after_step(*this, time_s());
  fill_truth();
  if (truth_callback_) truth_callback_(truth_);
}

void World::step_until(double t_s) {
  const auto target = static_cast<std::int64_t>(std::llround(t_s / params_.step_s));
  while (steps_ < target) step();
}

void World::apply_drag() {
  if (params_.air_density_kg_m3 <= 0.0) return;
  const Eigen::Vector3d& w = wind_.wind_world_m_s();
  for (const BodyInfo& b : bodies_) {
    if (b.drag_area_body_m2.isZero() || !is_dynamic(b.body)) continue;
    const dReal* v = dBodyGetLinearVel(b.body);
    dVector3 rel_body;
    dBodyVectorFromWorld(b.body, v[0] - w[0], v[1] - w[1], v[2] - w[2], rel_body);
    const Eigen::Vector3d f =
        quadratic_drag_body_n(Eigen::Vector3d(rel_body[0], rel_body[1], rel_body[2]),
                              b.drag_area_body_m2, params_.air_density_kg_m3);
    dBodyAddRelForce(b.body, f[0], f[1], f[2]);
  }
}

void World::near_callback(void* data, dGeomID a, dGeomID b) {
  static_cast<World*>(data)->collide_pair(a, b);
}

void World::collide_pair(dGeomID a, dGeomID b) {
  dBodyID ba = dGeomGetBody(a);
  dBodyID bb = dGeomGetBody(b);
  if (ba == bb) return;                            // same body, or both static
  if (!is_dynamic(ba) && !is_dynamic(bb)) return;  // static/kinematic pairs never touch
  // Bodies joined by a joint (a gripper's links, a held disk) do not collide: the
  // joint already fixes how they meet, and overlapping links would fight it.
  if (ba != nullptr && bb != nullptr && dAreConnectedExcluding(ba, bb, dJointTypeContact) != 0) {
    return;
  }
  const GeomId ia = geom_id(a);
  const GeomId ib = geom_id(b);
  if (ia < 0 || ib < 0) return;  // unregistered helper geom (rays)
  const int n =
      dCollide(a, b, static_cast<int>(scratch_.size()), &scratch_[0].geom, sizeof(dContact));
  if (n <= 0) return;
  const double mu =
      std::sqrt(materials_[static_cast<std::size_t>(geoms_[static_cast<std::size_t>(ia)].material)]
                    .friction_mu *
                materials_[static_cast<std::size_t>(geoms_[static_cast<std::size_t>(ib)].material)]
                    .friction_mu);
  for (int i = 0; i < n; ++i) {
    dContact& c = scratch_[static_cast<std::size_t>(i)];
    // Approx1: friction scales with the normal force (Coulomb), not a fixed force limit.
    c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
    c.surface.mu = mu;
    c.surface.soft_erp = contact_erp_;
    c.surface.soft_cfm = contact_cfm_;
    dJointID j = dJointCreateContact(world_, contact_group_, &c);
    dJointAttach(j, ba, bb);
    contacts_.push_back({ia, ib, Eigen::Vector3d(c.geom.pos[0], c.geom.pos[1], c.geom.pos[2]),
                         Eigen::Vector3d(c.geom.normal[0], c.geom.normal[1], c.geom.normal[2]),
                         c.geom.depth});
  }
}

void World::aim_ray(const Eigen::Vector3d& origin_world_m, const Eigen::Vector3d& dir_world,
                    double length_m) const {
  dGeomRaySetLength(ray_, length_m);
  dGeomRaySet(ray_, origin_world_m.x(), origin_world_m.y(), origin_world_m.z(), dir_world.x(),
              dir_world.y(), dir_world.z());
}

// dSpaceCollide2 calls this for every geom of the space whose bounding box the
// ray's overlaps; the narrow phase is ODE's ray collider for that geom class.
void World::ray_callback(void* data, dGeomID a, dGeomID b) {
  auto* q = static_cast<RayQuery*>(data);
  dGeomID geom = a == q->ray ? b : a;
  const GeomId id = geom_id(geom);
  if (id < 0) return;  // unregistered helper geom
  dBodyID body = dGeomGetBody(geom);
  const auto& ignore = q->ignore_bodies;
  if (body != nullptr && std::find(ignore.begin(), ignore.end(), body) != ignore.end()) return;
  dContactGeom cg;
  if (dCollide(q->ray, geom, 1, &cg, sizeof(dContactGeom)) <= 0) return;
  if (!q->best || cg.depth < q->best->distance_m) q->best = make_hit(id, geom, cg, q->dir_world);
}

std::optional<RayHit> World::cast_ray(const Eigen::Vector3d& origin_world_m,
                                      const Eigen::Vector3d& dir_world, double length_m,
                                      std::span<const dBodyID> ignore_bodies) const {
  aim_ray(origin_world_m, dir_world, length_m);
  RayQuery q{ray_, dir_world, ignore_bodies, std::nullopt};
  dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(space_), &q, &World::ray_callback);
  return q.best;
}

std::optional<RayHit> World::cast_ray_to_ferromagnetic(const Eigen::Vector3d& origin_world_m,
                                                       const Eigen::Vector3d& dir_world,
                                                       double length_m) const {
  aim_ray(origin_world_m, dir_world, length_m);
  std::optional<RayHit> best;
  for (GeomId id : ferromagnetic_geoms_) {
    dGeomID g = geoms_[static_cast<std::size_t>(id)].geom;
    dContactGeom cg;
    if (dCollide(ray_, g, 1, &cg, sizeof(dContactGeom)) > 0) {
      if (!best || cg.depth < best->distance_m) best = make_hit(id, g, cg, dir_world);
    }
  }
  return best;
}

void World::guard_finite() {
  for (BodyInfo& b : bodies_) {
    if (finite(dBodyGetPosition(b.body), 3) && finite(dBodyGetLinearVel(b.body), 3) &&
        finite(dBodyGetAngularVel(b.body), 3) && finite(dBodyGetQuaternion(b.body), 4)) {
      continue;
    }
    // Counted, not crashed on: park the body at rest at the origin, upright.
    ++nan_resets_;
    dBodySetPosition(b.body, 0, 0, 1);
    const dReal q[4] = {1, 0, 0, 0};
    dBodySetQuaternion(b.body, q);
    dBodySetLinearVel(b.body, 0, 0, 0);
    dBodySetAngularVel(b.body, 0, 0, 0);
  }
}

void World::fill_truth() {
  truth_.step = steps_;
  truth_.t_s = time_s();
  truth_.wind_world_m_s = wind_.wind_world_m_s();
  truth_.bodies.resize(bodies_.size());
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    dBodyID b = bodies_[i].body;
    BodyTruth& t = truth_.bodies[i];
    const dReal* p = dBodyGetPosition(b);
    const dReal* q = dBodyGetQuaternion(b);
    const dReal* v = dBodyGetLinearVel(b);
    const dReal* w = dBodyGetAngularVel(b);
    t.body = static_cast<BodyId>(i);
    t.p_world_m = {p[0], p[1], p[2]};
    t.q_world_body = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    t.v_world_m_s = {v[0], v[1], v[2]};
    t.w_world_rad_s = {w[0], w[1], w[2]};
  }
  // Touching pairs, merged per pair and sorted, then compared with the last step.
  previous_pairs_.swap(truth_.contacts);
  truth_.contacts.clear();
  for (const ContactPoint& c : contacts_) {
    const GeomId a = std::min(c.geom_a, c.geom_b);
    const GeomId b = std::max(c.geom_a, c.geom_b);
    auto it = std::find_if(truth_.contacts.begin(), truth_.contacts.end(),
                           [&](const ContactTruth& t) { return t.geom_a == a && t.geom_b == b; });
    if (it == truth_.contacts.end()) {
      truth_.contacts.push_back({a, b, 0, 0.0, Eigen::Vector3d::Zero()});
      it = truth_.contacts.end() - 1;
    }
    ++it->points;
    it->max_depth_m = std::max(it->max_depth_m, c.depth_m);
    it->p_world_m += c.p_world_m;
  }
  for (ContactTruth& t : truth_.contacts) t.p_world_m /= t.points;
  auto less = [](const ContactTruth& x, const ContactTruth& y) {
    return x.geom_a != y.geom_a ? x.geom_a < y.geom_a : x.geom_b < y.geom_b;
  };
  std::sort(truth_.contacts.begin(), truth_.contacts.end(), less);
  truth_.events.clear();
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < previous_pairs_.size() || j < truth_.contacts.size()) {
    if (j == truth_.contacts.size() ||
        (i < previous_pairs_.size() && less(previous_pairs_[i], truth_.contacts[j]))) {
      truth_.events.push_back(
          {ContactEvent::Kind::kEnd, previous_pairs_[i].geom_a, previous_pairs_[i].geom_b});
      ++i;
    } else if (i == previous_pairs_.size() || less(truth_.contacts[j], previous_pairs_[i])) {
      truth_.events.push_back(
          {ContactEvent::Kind::kBegin, truth_.contacts[j].geom_a, truth_.contacts[j].geom_b});
      ++j;
    } else {
      ++i;
      ++j;
    }
  }
  truth_.switches.clear();
  truth_.signals.clear();
  for (const Actor* a : actors_) a->append_truth(truth_);
}

}  // namespace rig::world
