#pragma once
// A picking MAV's payload in a run: the gripper hanging under its body, the
// downward LIDAR-Lite v3, the rod switch through a contact-switch bank (bounce,
// stuck faults), and the payload node emulator on a CAN bus the rig owns (the
// hub of a CAN-over-UDP bus on loopback by default, or SocketCAN). Each physics
// step the magnet follows the node's state and the node reads the rod switch,
// the magnet and the latest LIDAR sample; its frames go out on the bus. The
// host's magnet commands come in with receive().
//
//   MavPayload payload(world, mav, setup);
//   // each physics step, after world.step():
//   payload.step(t_s, dt_s);
//   // each control period:
//   payload.receive(t_s);
// Parameters: models/devices/gripper.yaml, models/devices/payload_node.yaml,
// models/vehicles/picking_payload.yaml, models/sensors/lidar_lite_v3.yaml,
// models/sensors/contact_switches.yaml. docs/gripper.md.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "firmware_bridge/transport/can_bus.hpp"
#include "rig/devices/payload_node_emulator.hpp"
#include "rig/payload/gripper.hpp"
#include "rig/payload/lidar_rangefinder.hpp"
#include "rig/sensors/contact_switch.hpp"
#include "rig/world/world.hpp"

namespace rig::app {

struct MavPayloadSetup {
  std::filesystem::path models_dir{};  //!< models/
  std::string id{};                    //!< the vehicle id (names the bodies)
  //! The rig's end of the bus: "udp-hub:HOST:PORT" or "socketcan:IFNAME".
  std::string bus_address{};
  double body_height_m = 0.0;  //!< the body origin's height above the ground at the start [m]
  bool switch_bounce = true;   //!< false (ideal sensors): the rod switch follows the rod exactly
  std::uint64_t seed = 0;      //!< LIDAR and switch noise
};

class MavPayload {
 public:
  //! Builds the gripper (rod resting on the ground if the MAV stands) and the LIDAR on
  //! `mav_body`, and opens the bus; throws ParameterError for bad files and
  //! std::system_error / UriError when the bus cannot open.
  MavPayload(world::World& world, dBodyID mav_body, const MavPayloadSetup& setup);

  //! After a physics step that ended at `t_s` and lasted `dt_s`.
  void step(double t_s, double dt_s);
  //! Takes the frames waiting on the bus (magnet commands) at `t_s`.
  void receive(double t_s);

  //! The address a host opens to join the bus ("udp:HOST:PORT" or "socketcan:IFNAME").
  std::string host_address() const;
  payload::Gripper& gripper() { return *gripper_; }
  const payload::Gripper& gripper() const { return *gripper_; }
  payload::LidarRangeFinder& lidar() { return *lidar_; }
  const payload::LidarRangeFinder& lidar() const { return *lidar_; }
  sensors::ContactSwitchBank& rod_switch() { return rod_switch_; }
  devices::PayloadNodeEmulator& node() { return node_; }
  const devices::PayloadNodeEmulator& node() const { return node_; }
  const firmware_bridge::transport::CanBus& bus() const { return *bus_; }
  //! Truth: simulated time the gripper's magnet was energised [s].
  double magnet_on_s() const { return magnet_on_s_; }
  //! Frames from the bus that were not the node's (extended, remote) [count].
  std::uint64_t foreign_frames() const { return foreign_frames_; }

 private:
  std::unique_ptr<payload::Gripper> gripper_;
  std::unique_ptr<payload::LidarRangeFinder> lidar_;
  sensors::ContactSwitchBank rod_switch_;
  devices::PayloadNodeEmulator node_;
  std::unique_ptr<firmware_bridge::transport::CanBus> bus_;
  double magnet_on_s_ = 0.0;
  std::uint64_t foreign_frames_ = 0;
};

}  // namespace rig::app
