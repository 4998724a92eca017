#include "rig/world/disks.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include "firmware_bridge/params/eigen_values.hpp"

namespace rig::world {

using firmware_bridge::params::ParameterNode;
using firmware_bridge::params::vector3;

DiskBodyParams load_disk_body(const ParameterNode& n) {
  DiskBodyParams b;
  b.mass_kg = n.number("mass_kg", 1e-3, 100.0);
  b.diameter_m = n.number("diameter_m", 0.01, 5.0);
  b.thickness_m = n.number("thickness_m", 0.001, 1.0);
  b.friction_mu = n.number("friction_mu", 0.0, 5.0);
  b.ferromagnetic = n.boolean("ferromagnetic");
  b.drag_area_m2 = vector3(n, "drag_area_m2");
  return b;
}

namespace {

DiskPlacement load_placement(const ParameterNode& n) {
  DiskPlacement d;
  d.name = n.text("name");
  d.colour = n.choice("colour", {"red", "green", "blue", "yellow", "orange"});
  d.rgb = vector3(n, "rgb");
  if (d.rgb.minCoeff() < 0.0 || d.rgb.maxCoeff() > 1.0) n.fail("rgb", "three values in [0, 1]");
  d.p_world_m = vector3(n, "p_world_m");
  d.yaw_rad = n.number_or("yaw_rad", 0.0);
  return d;
}

}  // namespace

DiskFieldParams DiskFieldParams::load(const ParameterNode& root) {
  DiskFieldParams p;
  p.body = load_disk_body(root.child("disk"));
  const ParameterNode list = root.child("placements");
  if (!list.is_sequence()) root.fail("placements", "a list of disks");
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ParameterNode n = list.element(i);
    p.disks.push_back(load_placement(n));
    if (!names.insert(p.disks.back().name).second) n.fail("name", "a name no other disk has");
  }
  return p;
}

DiskFieldParams DiskFieldParams::load_named(const std::string& models_dir,
                                            const std::string& name) {
  return load(
      ParameterNode::load_file(std::filesystem::path(models_dir) / "arenas" / (name + ".yaml")));
}

Disks::Disks(World& world, const DiskFieldParams& params) : params_(params) {
  const DiskBodyParams& b = params_.body;
  const MaterialId steel = world.add_material({"disk", b.friction_mu, b.ferromagnetic});
  const double radius = 0.5 * b.diameter_m;
  for (const DiskPlacement& d : params_.disks) {
    dBodyID body = dBodyCreate(world.ode_world());
    dMass m;
    dMassSetCylinderTotal(&m, b.mass_kg, 3, radius, b.thickness_m);  // axis along body z
    dBodySetMass(body, &m);
    dBodySetPosition(body, d.p_world_m.x(), d.p_world_m.y(), d.p_world_m.z() + 0.5 * b.thickness_m);
    const dReal q[4] = {std::cos(0.5 * d.yaw_rad), 0, 0, std::sin(0.5 * d.yaw_rad)};
    dBodySetQuaternion(body, q);
    dGeomID g = dCreateCylinder(world.ode_space(), radius, b.thickness_m);
    dGeomSetBody(g, body);
    geoms_.push_back(world.add_geom(g, d.name, steel, -1));
    body_ids_.push_back(world.add_body(body, d.name, b.drag_area_m2));
    bodies_.push_back(body);
  }
}

std::optional<std::size_t> Disks::index_of(dBodyID body) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i] == body) return i;
  }
  return std::nullopt;
}

Eigen::Vector3d Disks::top_centre_world_m(std::size_t i) const {
  dVector3 p;
  dBodyGetRelPointPos(bodies_.at(i), 0, 0, 0.5 * params_.body.thickness_m, p);
  return {p[0], p[1], p[2]};
}

}  // namespace rig::world
