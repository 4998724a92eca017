#include "rig/app/mav_payload.hpp"

#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/payload/can_conversion.hpp"

namespace rig::app {

namespace fs = std::filesystem;
namespace pl = firmware_bridge::payload;
namespace transport = firmware_bridge::transport;
using firmware_bridge::params::ParameterNode;

namespace {

sensors::ContactSwitchParams rod_switch_params(const MavPayloadSetup& s) {
  auto p = sensors::ContactSwitchParams::load(
      ParameterNode::load_file(s.models_dir / "sensors/contact_switches.yaml"));
  if (!s.switch_bounce) p.bounce_duration_s = 0.0;
  return p;
}

devices::PayloadNodeConfig node_config(const MavPayloadSetup& s) {
  return devices::PayloadNodeConfig::load(
      ParameterNode::load_file(s.models_dir / "devices/payload_node.yaml"));
}

}  // namespace

MavPayload::MavPayload(world::World& world, dBodyID mav_body, const MavPayloadSetup& setup)
    : rod_switch_(rod_switch_params(setup), 1, setup.seed ^ 0x726f64ULL),
      node_(node_config(setup)),
      bus_(transport::open_can_bus(setup.bus_address)) {
  const auto layout = ParameterNode::load_file(setup.models_dir / "vehicles/picking_payload.yaml");
  const auto pivot = layout.child("gripper").numbers("pivot_p_body_m", 3);
  const auto gripper_params = payload::GripperParams::load(
      ParameterNode::load_file(setup.models_dir / "devices/gripper.yaml"));
  // Standing, the rod rests on the ground (pushed in); extended it would start in it.
  gripper_ = std::make_unique<payload::Gripper>(
      world, mav_body, Eigen::Vector3d(pivot[0], pivot[1], pivot[2]), gripper_params, setup.id,
      setup.body_height_m + pivot[2]);
  lidar_ = std::make_unique<payload::LidarRangeFinder>(
      world, mav_body, payload::LidarMount::load(layout.child("lidar")),
      sensors::LidarLiteParams::load(
          ParameterNode::load_file(setup.models_dir / "sensors/lidar_lite_v3.yaml")),
      setup.seed);
  // The gripper is part of the MAV: its beam passes it (a held disk still blocks it).
  lidar_->ignore_body(gripper_->tube_body());
  lidar_->ignore_body(gripper_->rod_body());
}

void MavPayload::step(double t_s, double dt_s) {
  // The node drives the magnet; the gripper acts on it from the next physics step.
  gripper_->set_magnet(node_.magnet_on());
  if (gripper_->magnet_on()) magnet_on_s_ += dt_s;
  devices::PayloadNodeInputs inputs;
  inputs.rod_switch_closed =
      (rod_switch_.step(dt_s, gripper_->rod_switch_closed() ? 1 : 0) & 1) != 0;
  inputs.lidar = lidar_->latest();
  inputs.lidar_fresh = lidar_->take_fresh();
  for (const auto& frame : node_.update(t_s, inputs)) bus_->send(pl::to_can_frame(frame));
}

void MavPayload::receive(double t_s) {
  while (const auto frame = bus_->receive()) {
    if (const auto f = pl::from_can_frame(*frame)) {
      node_.receive(t_s, *f);
    } else {
      ++foreign_frames_;
    }
  }
}

std::string MavPayload::host_address() const {
  const std::string hub = bus_->describe();
  const std::string prefix = "udp-hub:";
  if (hub.rfind(prefix, 0) == 0) return "udp:" + hub.substr(prefix.size());
  return hub;
}

}  // namespace rig::app
