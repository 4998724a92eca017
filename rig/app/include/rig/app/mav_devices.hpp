#pragma once
// The devices of one MAV in a run, each keeping the contract of device.hpp:
// the N1 flight controller on a pty, the foot-switch bridge on a pty, the
// cameras on Unix sockets and, for a picking MAV, the payload node on CAN.
// scenario_builder.hpp makes them from the scenario; the run calls them in
// stage order across all MAVs.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "rig/aircraft/fc_vehicle_adapter.hpp"
#include "rig/app/device.hpp"
#include "rig/app/mav_cameras.hpp"
#include "rig/app/mav_payload.hpp"
#include "rig/devices/flight_controller_emulator.hpp"
#include "rig/devices/flight_controller_link.hpp"
#include "rig/devices/foot_switch_emulator.hpp"
#include "rig/render/scene.hpp"
#include "rig/sensors/contact_switch.hpp"
#include "rig/vehicle/matrice100.hpp"

namespace rig::app {

//! The N1: its inner loops on the vehicle adapter, its wire on a pty.
class FlightControllerDevice final : public Device {
 public:
  FlightControllerDevice(std::unique_ptr<devices::FlightControllerEmulator> emulator,
                         std::unique_ptr<firmware_bridge::transport::VirtualSerialDevice> line,
                         aircraft::FcVehicleAdapter& adapter, std::int64_t period_ns,
                         std::uint32_t baud_rate);
  DeviceStage stage() const override { return DeviceStage::flight_controller; }
  //! The line rate the N1 talks at [bit/s].
  std::uint32_t baud_rate() const { return baud_rate_; }
  void step(const StepTime& t) override;
  void write_outputs(std::int64_t t_ns) override;
  //! The pump takes the FC's input (link()): take_all() paced, take_reply() in lockstep.
  void receive(std::int64_t) override {}

  devices::FlightControllerLink& link() { return link_; }
  devices::FlightControllerEmulator& emulator() { return *emulator_; }
  const devices::FlightControllerEmulator& emulator() const { return *emulator_; }
  firmware_bridge::transport::VirtualSerialDevice& line() { return *line_; }
  const firmware_bridge::transport::VirtualSerialDevice& line() const { return *line_; }

 private:
  std::unique_ptr<devices::FlightControllerEmulator> emulator_;
  std::unique_ptr<firmware_bridge::transport::VirtualSerialDevice> line_;
  aircraft::FcVehicleAdapter& adapter_;
  devices::FlightControllerLink link_;
  std::uint32_t baud_rate_;
};

//! The foot-switch bridge: the body's contacts through the switch bank (bounce,
//! stuck faults) to the bridge's frames on a pty.
class FootSwitchDevice final : public Device {
 public:
  FootSwitchDevice(const vehicle::Matrice100& body,
                   std::unique_ptr<sensors::ContactSwitchBank> switches,
                   std::unique_ptr<devices::FootSwitchEmulator> bridge,
                   std::unique_ptr<firmware_bridge::transport::VirtualSerialDevice> line,
                   double step_s);
  DeviceStage stage() const override { return DeviceStage::foot_switches; }
  void step(const StepTime& t) override;
  void write_outputs(std::int64_t t_ns) override;
  void receive(std::int64_t) override {}

  sensors::ContactSwitchBank& switches() { return *switches_; }
  const devices::FootSwitchEmulator& bridge() const { return *bridge_; }
  firmware_bridge::transport::VirtualSerialDevice& line() { return *line_; }
  const firmware_bridge::transport::VirtualSerialDevice& line() const { return *line_; }

 private:
  const vehicle::Matrice100& body_;
  std::unique_ptr<sensors::ContactSwitchBank> switches_;
  std::unique_ptr<devices::FootSwitchEmulator> bridge_;
  std::unique_ptr<firmware_bridge::transport::VirtualSerialDevice> line_;
  double step_s_;
};

//! What the cameras see at a time: built once per physics step for all MAVs.
class SceneCache {
 public:
  using Builder = std::function<render::Scene(double t_s)>;
  explicit SceneCache(Builder build) : build_(std::move(build)) {}
  const render::Scene& at(std::int64_t t_ns);

 private:
  Builder build_;
  std::int64_t t_ns_ = -1;
  render::Scene scene_;
};

//! The MAV's cameras: exposures due after each physics step, streamed on sockets.
class CameraDevice final : public Device {
 public:
  //! `late`: the pump's flag, set while a paced rig runs behind the wall clock.
  CameraDevice(std::unique_ptr<MavCameras> cameras, const vehicle::Matrice100& body,
               SceneCache& scenes, const bool& late);
  DeviceStage stage() const override { return DeviceStage::cameras; }
  void step(const StepTime& t) override;
  void write_outputs(std::int64_t) override { cameras_->service(); }
  void receive(std::int64_t) override {}
  const MavCameras& cameras() const { return *cameras_; }
  MavCameras& cameras() { return *cameras_; }

 private:
  std::unique_ptr<MavCameras> cameras_;
  const vehicle::Matrice100& body_;
  SceneCache& scenes_;
  const bool& late_;
};

//! A picking MAV's gripper, LIDAR and payload node on CAN.
class PayloadDevice final : public Device {
 public:
  PayloadDevice(std::unique_ptr<MavPayload> payload, double step_s);
  DeviceStage stage() const override { return DeviceStage::payload; }
  void step(const StepTime& t) override { payload_->step(t.t_s, step_s_); }
  void write_outputs(std::int64_t) override {}  // the node writes its frames as it steps
  void receive(std::int64_t t_ns) override { payload_->receive(t_ns * 1e-9); }
  MavPayload& payload() { return *payload_; }
  const MavPayload& payload() const { return *payload_; }

 private:
  std::unique_ptr<MavPayload> payload_;
  double step_s_;
};

//! One MAV's devices. The FC and the foot switches every MAV has; cameras and
//! payload by role.
struct MavDevices {
  std::unique_ptr<FlightControllerDevice> fc;
  std::unique_ptr<FootSwitchDevice> feet;
  std::unique_ptr<CameraDevice> cameras;   // none for a role without cameras
  std::unique_ptr<PayloadDevice> payload;  // role picking
  //! Every device this MAV has, in stage order.
  std::vector<Device*> all() const;
};

//! Calls every device of a run in the order of device.hpp (stable: scenario order
//! within a stage).
class DeviceSchedule {
 public:
  void add(Device& device);
  void step(const StepTime& t);
  void write_outputs(std::int64_t t_ns);
  void receive(std::int64_t t_ns);
  const std::vector<Device*>& devices() const { return by_stage_; }

 private:
  std::vector<Device*> by_stage_;  // write and receive order
  std::vector<Device*> by_step_;   // physics-step order
};

}  // namespace rig::app
