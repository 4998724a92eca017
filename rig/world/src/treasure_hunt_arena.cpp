#include "rig/world/treasure_hunt_arena.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "firmware_bridge/params/eigen_values.hpp"

namespace rig::world {

using firmware_bridge::params::ParameterNode;
using firmware_bridge::params::vector3;

namespace {

constexpr std::array<const char*, 4> kColours{"red", "green", "blue", "yellow"};
constexpr double kPi = std::numbers::pi;

Eigen::Vector2d vector2(const ParameterNode& n, const std::string& key) {
  const auto v = n.numbers(key, 2);
  return {v[0], v[1]};
}

SquareZone load_zone(const ParameterNode& n) {
  return {vector2(n, "centre_world_m"), n.number("size_m", 0.1, 1000.0)};
}

// splitmix64: small, portable and the same on every machine and standard library
// (std::uniform_real_distribution is not), so a layout number is one arena everywhere.
class LayoutRandom {
 public:
  explicit LayoutRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

// An object's footprint for the spacing rules: a centre and the radius it needs.
struct Footprint {
  Eigen::Vector2d p;
  double radius_m;
};

}  // namespace

bool SquareZone::contains(const Eigen::Vector2d& p, double margin_m) const {
  const double half = 0.5 * size_m + margin_m;
  return std::abs(p.x() - centre_world_m.x()) <= half &&
         std::abs(p.y() - centre_world_m.y()) <= half;
}

TreasureHuntArenaParams TreasureHuntArenaParams::load(const ParameterNode& root) {
  TreasureHuntArenaParams p;
  const auto layout = root.child("layout");
  for (double s : layout.numbers("layout_seeds")) {
    if (s < 0 || s != std::floor(s)) layout.fail("layout_seeds", "non-negative whole numbers");
    p.layout_seeds.push_back(static_cast<std::uint64_t>(s));
  }
  if (p.layout_seeds.empty()) layout.fail("layout_seeds", "at least one seed");
  const auto counts = layout.numbers("static_disks", 4);
  for (std::size_t i = 0; i < 4; ++i) {
    if (counts[i] < 0 || counts[i] > 50 || counts[i] != std::floor(counts[i]))
      layout.fail("static_disks", "four whole counts in [0, 50]");
    p.static_disks[i] = static_cast<int>(counts[i]);
  }
  p.moving_disks = static_cast<int>(layout.integer("moving_disks", 0, 10));
  p.orange_objects = static_cast<int>(layout.integer("orange_objects", 0, 10));
  p.field_margin_m = layout.number("field_margin_m", 0.0, 100.0);
  p.min_spacing_m = layout.number("min_spacing_m", 0.0, 100.0);
  p.zone_clearance_m = layout.number("zone_clearance_m", 0.0, 100.0);
  p.start_zone = load_zone(root.child("start_zone"));
  const auto drop = root.child("drop_zone");
  p.drop_zone = load_zone(drop);
  p.box_zone_margin_m = drop.number("box_margin_m", 0.0, 100.0);
  const auto box = root.child("drop_box");
  p.box = {box.number("size_x_m", 0.05, 20.0), box.number("size_y_m", 0.05, 20.0),
           box.number("wall_height_m", 0.01, 5.0), box.number("wall_thickness_m", 0.001, 1.0),
           box.number("friction_mu", 0.0, 5.0)};
  if (2 * p.box.wall_thickness_m >= std::min(p.box.size_x_m, p.box.size_y_m))
    box.fail("wall_thickness_m", "walls thinner than half the box");
  const auto base = root.child("moving_base");
  // The rules' limit, 5 km/h: a faster base is not the challenge's.
  p.base = {base.number("size_m", 0.05, 10.0), base.number("height_m", 0.01, 5.0),
            base.number("speed_m_s", 0.0, 5.0 / 3.6), base.number("circle_radius_m", 0.1, 100.0),
            base.number("friction_mu", 0.0, 5.0)};
  p.orange_size_m = vector3(root.child("orange_object"), "size_m");
  const auto marks = root.child("markings");
  p.markings = static_cast<int>(marks.integer("count", 0, 1000));
  p.marking_length_m = vector2(marks, "length_m");
  p.marking_width_m = vector2(marks, "width_m");
  const auto rgb = marks.numbers("rgb");
  if (rgb.empty() || rgb.size() % 3 != 0) marks.fail("rgb", "RGB triples (a multiple of three)");
  for (std::size_t i = 0; i < rgb.size(); i += 3)
    p.marking_rgb.emplace_back(rgb[i], rgb[i + 1], rgb[i + 2]);
  const auto colours = root.child("colours");
  for (std::size_t i = 0; i < 4; ++i) p.disk_rgb[i] = vector3(colours, kColours[i]);
  p.disk = load_disk_body(root.child("disk"));
  return p;
}

TreasureHuntArenaParams TreasureHuntArenaParams::load_named(const std::string& models_dir,
                                                            const std::string& name) {
  return load(
      ParameterNode::load_file(std::filesystem::path(models_dir) / "arenas" / (name + ".yaml")));
}

Eigen::Vector2d MovingBasePath::p_world_m(double t_s) const {
  const double a = phase_rad + yaw_rate_rad_s() * t_s;
  return centre_world_m + radius_m * Eigen::Vector2d(std::cos(a), std::sin(a));
}

Eigen::Vector2d MovingBasePath::v_world_m_s(double t_s) const {
  const double a = phase_rad + yaw_rate_rad_s() * t_s;
  return yaw_rate_rad_s() * radius_m * Eigen::Vector2d(-std::sin(a), std::cos(a));
}

double MovingBasePath::yaw_rad(double t_s) const {
  return phase_rad + yaw_rate_rad_s() * t_s + direction * 0.5 * kPi;
}

int layout_for_seed(const TreasureHuntArenaParams& params, std::uint64_t scenario_seed) {
  const std::uint64_t n = params.layout_seeds.size();
  return static_cast<int>((scenario_seed + n - 1) % n) + 1;
}

// Rejection sampling: each object at a uniform position inside the field's margin,
// kept when it clears both zones and every object placed before it. The order is
// fixed (bases first: they need the most room), so a seed gives one layout.
TreasureHuntLayout generate_layout(const TreasureHuntArenaParams& params, const ArenaParams& arena,
                                   int number) {
  if (number < 1 || number > static_cast<int>(params.layout_seeds.size()))
    throw std::out_of_range("treasure-hunt layout " + std::to_string(number) + " of " +
                            std::to_string(params.layout_seeds.size()));
  TreasureHuntLayout out;
  out.number = number;
  out.seed = params.layout_seeds[static_cast<std::size_t>(number - 1)];
  out.start_zone = params.start_zone;
  out.drop_zone = params.drop_zone;
  LayoutRandom rng(out.seed);
  std::vector<Footprint> placed;
  const auto draw = [&](double radius_m, const char* what) {
    const double hx = 0.5 * arena.length_x_m - params.field_margin_m - radius_m;
    const double hy = 0.5 * arena.width_y_m - params.field_margin_m - radius_m;
    for (int attempt = 0; attempt < 100000; ++attempt) {
      const Eigen::Vector2d p(rng.uniform(-hx, hx), rng.uniform(-hy, hy));
      const double clear = params.zone_clearance_m + radius_m;
      if (params.start_zone.contains(p, clear) || params.drop_zone.contains(p, clear)) continue;
      bool free = true;
      for (const auto& f : placed)
        free = free && (p - f.p).norm() >= f.radius_m + radius_m + params.min_spacing_m;
      if (!free) continue;
      placed.push_back({p, radius_m});
      return p;
    }
    throw std::runtime_error(std::string("treasure-hunt layout: no room for ") + what +
                             " with the spacing rules");
  };
  // The box: anywhere in the zone that keeps its whole footprint inside.
  const double box_reach =
      0.5 * std::hypot(params.box.size_x_m, params.box.size_y_m) + params.box_zone_margin_m;
  const double box_free = 0.5 * params.drop_zone.size_m - box_reach;
  if (box_free < 0) throw std::runtime_error("treasure-hunt layout: the drop box exceeds its zone");
  out.box_centre_world_m =
      params.drop_zone.centre_world_m +
      Eigen::Vector2d(rng.uniform(-box_free, box_free), rng.uniform(-box_free, box_free));
  out.box_yaw_rad = rng.uniform(-kPi, kPi);

  const double base_reach = params.base.circle_radius_m + 0.5 * std::sqrt(2.0) * params.base.size_m;
  for (int k = 0; k < params.moving_disks; ++k) {
    MovingBasePath path{.centre_world_m = draw(base_reach, "a moving base"),
                        .radius_m = params.base.circle_radius_m,
                        .speed_m_s = params.base.speed_m_s,
                        .phase_rad = rng.uniform(-kPi, kPi),
                        .direction = rng.uniform(0, 1) < 0.5 ? -1.0 : 1.0};
    out.bases.push_back(path);
  }
  for (int k = 0; k < params.orange_objects; ++k) {
    const Eigen::Vector2d p = draw(0.5 * params.orange_size_m.x(), "an orange object");
    out.orange.push_back({p, rng.uniform(-kPi, kPi)});
  }
  for (std::size_t c = 0; c < 4; ++c) {
    for (int k = 0; k < params.static_disks[c]; ++k) {
      DiskPlacement d{.name = std::string(kColours[c]) + "_" + std::to_string(k + 1),
                      .colour = kColours[c],
                      .rgb = params.disk_rgb[c]};
      const Eigen::Vector2d p = draw(0.5 * params.disk.diameter_m, "a disk");
      d.p_world_m = {p.x(), p.y(), 0.0};
      d.yaw_rad = rng.uniform(-kPi, kPi);
      out.disks.push_back(d);
    }
  }
  out.static_count = out.disks.size();
  for (std::size_t k = 0; k < out.bases.size(); ++k) {
    const Eigen::Vector2d p = out.bases[k].p_world_m(0.0);
    out.disks.push_back({.name = "yellow_moving_" + std::to_string(k + 1),
                         .colour = "yellow",
                         .rgb = params.disk_rgb[3],
                         .p_world_m = {p.x(), p.y(), params.base.height_m},
                         .yaw_rad = 0.0});
  }
  // Paint goes anywhere on the field (also under objects): it is only colour.
  const double hx = 0.5 * arena.length_x_m, hy = 0.5 * arena.width_y_m;
  for (int k = 0; k < params.markings; ++k) {
    GroundPaint g;
    g.centre_world_m = {rng.uniform(-hx + 2, hx - 2), rng.uniform(-hy + 2, hy - 2)};
    g.length_m = rng.uniform(params.marking_length_m.x(), params.marking_length_m.y());
    g.width_m = rng.uniform(params.marking_width_m.x(), params.marking_width_m.y());
    g.yaw_rad = rng.uniform(-kPi, kPi);
    g.rgb = params.marking_rgb[rng.next() % params.marking_rgb.size()];
    out.paint.push_back(g);
  }
  return out;
}

bool inside_drop_box(const DropBoxParams& box, const Eigen::Vector2d& centre, double yaw_rad,
                     const Eigen::Vector3d& p) {
  const Eigen::Vector2d d = Eigen::Rotation2Dd(-yaw_rad) * (p.head<2>() - centre);
  return std::abs(d.x()) < 0.5 * box.size_x_m - box.wall_thickness_m &&
         std::abs(d.y()) < 0.5 * box.size_y_m - box.wall_thickness_m && p.z() > -0.05 &&
         p.z() < box.wall_height_m;
}

namespace {

dGeomID static_box(World& world, const Eigen::Vector3d& size_m, const Eigen::Vector3d& centre_m,
                   double yaw_rad) {
  dGeomID g = dCreateBox(world.ode_space(), size_m.x(), size_m.y(), size_m.z());
  dGeomSetPosition(g, centre_m.x(), centre_m.y(), centre_m.z());
  dMatrix3 r;
  dRFromAxisAndAngle(r, 0, 0, 1, yaw_rad);
  dGeomSetRotation(g, r);
  return g;
}

}  // namespace

TreasureHuntArena::TreasureHuntArena(World& world, const TreasureHuntArenaParams& params,
                                     const TreasureHuntLayout& layout)
    : params_(params), layout_(layout) {
  disks_ = std::make_unique<Disks>(world, DiskFieldParams{params.disk, layout.disks});
  world.add_actor(this);
  // Kinematic: the rig moves a base along its circle whatever lies on it; ODE carries
  // the disk by the contact's friction (its velocity is set, not just its position).
  // It floats a millimetre above the sand: kinematic and static geoms never touch.
  const MaterialId mat = world.add_material({"moving_base", params.base.friction_mu, false});
  const double s = params.base.size_m, h = params.base.height_m;
  for (std::size_t k = 0; k < layout.bases.size(); ++k) {
    dBodyID b = dBodyCreate(world.ode_world());
    dBodySetKinematic(b);
    dGeomID g = dCreateBox(world.ode_space(), s, s, h - 0.001);
    dGeomSetBody(g, b);
    const std::string name = "moving_base_" + std::to_string(k + 1);
    world.add_geom(g, name, mat, -1);
    world.add_body(b, name);
    bases_.push_back(b);
    place_base(k, 0.0, 0.0);
  }
  const MaterialId wood = world.add_material({"drop_box", params.box.friction_mu, false});
  const DropBoxParams& box = params.box;
  const Eigen::Rotation2Dd r(layout.box_yaw_rad);
  const double t = box.wall_thickness_m, zc = 0.5 * box.wall_height_m;
  // Two walls along x of the full length, two across between them.
  const std::array<std::pair<Eigen::Vector2d, Eigen::Vector2d>, 4> walls{{
      {{0, 0.5 * (box.size_y_m - t)}, {box.size_x_m, t}},
      {{0, -0.5 * (box.size_y_m - t)}, {box.size_x_m, t}},
      {{0.5 * (box.size_x_m - t), 0}, {t, box.size_y_m - 2 * t}},
      {{-0.5 * (box.size_x_m - t), 0}, {t, box.size_y_m - 2 * t}},
  }};
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const Eigen::Vector2d c = layout.box_centre_world_m + r * walls[i].first;
    dGeomID g = static_box(world, {walls[i].second.x(), walls[i].second.y(), box.wall_height_m},
                           {c.x(), c.y(), zc}, layout.box_yaw_rad);
    box_geoms_.push_back(world.add_geom(g, "drop_box/wall" + std::to_string(i), wood, -1));
  }
  const MaterialId plastic = world.add_material({"orange_object", 0.6, false});
  for (std::size_t i = 0; i < layout.orange.size(); ++i) {
    const auto& o = layout.orange[i];
    dGeomID g = static_box(
        world, params.orange_size_m,
        {o.centre_world_m.x(), o.centre_world_m.y(), 0.5 * params.orange_size_m.z()}, o.yaw_rad);
    world.add_geom(g, "orange_" + std::to_string(i + 1), plastic, -1);
  }
}

// The pose at the step's start and the velocity at its middle: ODE integrates a
// kinematic body with its velocity, so the base ends the step on its circle.
void TreasureHuntArena::place_base(std::size_t k, double t_s, double h_s) {
  const MovingBasePath& path = layout_.bases[k];
  const Eigen::Vector2d p = path.p_world_m(t_s);
  const Eigen::Vector2d v = path.v_world_m_s(t_s + 0.5 * h_s);
  dBodyID b = bases_[k];
  dBodySetPosition(b, p.x(), p.y(), 0.5 * params_.base.height_m + 0.0005);
  const double yaw = path.yaw_rad(t_s);
  const dReal q[4] = {std::cos(0.5 * yaw), 0, 0, std::sin(0.5 * yaw)};
  dBodySetQuaternion(b, q);
  dBodySetLinearVel(b, v.x(), v.y(), 0);
  dBodySetAngularVel(b, 0, 0, path.yaw_rate_rad_s());
}

void TreasureHuntArena::before_step(World&, double t_s, double h_s) {
  for (std::size_t k = 0; k < bases_.size(); ++k) place_base(k, t_s, h_s);
}

Eigen::Vector2d TreasureHuntArena::base_p_world_m(std::size_t k) const {
  const dReal* p = dBodyGetPosition(bases_.at(k));
  return {p[0], p[1]};
}

double TreasureHuntArena::base_yaw_rad(std::size_t k) const {
  const dReal* q = dBodyGetQuaternion(bases_.at(k));
  return 2.0 * std::atan2(q[3], q[0]);
}

std::optional<std::size_t> TreasureHuntArena::base_of_disk(std::size_t i) const {
  if (i < layout_.static_count || i >= layout_.disks.size()) return std::nullopt;
  return i - layout_.static_count;
}

}  // namespace rig::world
