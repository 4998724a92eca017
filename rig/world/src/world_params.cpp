#include "rig/world/world_params.hpp"

#include <filesystem>

#include "firmware_bridge/params/eigen_values.hpp"

namespace rig::world {

using firmware_bridge::params::ParameterNode;
using firmware_bridge::params::vector3;

WindParams WindParams::load(const ParameterNode& node) {
  WindParams p;
  p.steady_world_m_s = vector3(node, "steady_world_m_s");
  p.gust_std_horizontal_m_s = node.number("gust_std_horizontal_m_s");
  p.gust_std_vertical_m_s = node.number("gust_std_vertical_m_s");
  p.gust_correlation_time_s = node.number("gust_correlation_time_s");
  p.max_speed_m_s = node.number("max_speed_m_s");
  return p;
}

WorldParams WorldParams::load(const ParameterNode& root) {
  const ParameterNode ph = root.child("physics");
  WorldParams p;
  p.step_s = ph.number("step_s");
  p.gravity_m_s2 = ph.number("gravity_m_s2");
  p.quickstep_iterations = static_cast<int>(ph.integer("quickstep_iterations", 1, 1000));
  p.contact_stiffness_n_m = ph.number("contact_stiffness_n_m");
  p.contact_damping_n_s_m = ph.number("contact_damping_n_s_m");
  p.contact_surface_layer_m = ph.number("contact_surface_layer_m");
  p.max_contacts_per_pair = static_cast<int>(ph.integer("max_contacts_per_pair", 1, 64));
  p.air_density_kg_m3 = ph.number("air_density_kg_m3");
  p.ground_friction_mu = ph.number("ground_friction_mu");
  p.wind = WindParams::load(root.child("wind"));
  return p;
}

WorldParams WorldParams::load_default(const std::string& models_dir) {
  return load(
      ParameterNode::load_file(std::filesystem::path(models_dir) / "world" / "physics.yaml"));
}

}  // namespace rig::world
