#include "rig/app/mav_devices.hpp"

#include <algorithm>

namespace rig::app {

using firmware_bridge::transport::sim_time_point;

FlightControllerDevice::FlightControllerDevice(
    std::unique_ptr<devices::FlightControllerEmulator> emulator,
    std::unique_ptr<firmware_bridge::transport::VirtualSerialDevice> line,
    aircraft::FcVehicleAdapter& adapter, std::int64_t period_ns, std::uint32_t baud_rate)
    : emulator_(std::move(emulator)),
      line_(std::move(line)),
      adapter_(adapter),
      link_(*emulator_, *line_, period_ns),
      baud_rate_(baud_rate) {}

void FlightControllerDevice::step(const StepTime& t) {
  adapter_.update(t.t_s);
  link_.step(t.t_ns);
}

void FlightControllerDevice::write_outputs(std::int64_t t_ns) {
  link_.write_outputs(t_ns);
}

FootSwitchDevice::FootSwitchDevice(
    const vehicle::Matrice100& body, std::unique_ptr<sensors::ContactSwitchBank> switches,
    std::unique_ptr<devices::FootSwitchEmulator> bridge,
    std::unique_ptr<firmware_bridge::transport::VirtualSerialDevice> line, double step_s)
    : body_(body),
      switches_(std::move(switches)),
      bridge_(std::move(bridge)),
      line_(std::move(line)),
      step_s_(step_s) {}

void FootSwitchDevice::step(const StepTime& t) {
  std::uint8_t contacts = 0;
  const auto& feet = body_.foot_switches();
  for (std::size_t i = 0; i < feet.size(); ++i)
    contacts |= static_cast<std::uint8_t>(feet[i] ? 1u << i : 0u);
  const std::uint8_t closed = switches_->step(step_s_, contacts);
  const auto bytes = bridge_->update(t.t_s, closed);
  if (!bytes.empty()) line_->send(bytes, sim_time_point(t.t_ns));
}

void FootSwitchDevice::write_outputs(std::int64_t t_ns) {
  line_->service(sim_time_point(t_ns));
}

const render::Scene& SceneCache::at(std::int64_t t_ns) {
  if (t_ns != t_ns_) {
    scene_ = build_(t_ns * 1e-9);
    t_ns_ = t_ns;
  }
  return scene_;
}

CameraDevice::CameraDevice(std::unique_ptr<MavCameras> cameras, const vehicle::Matrice100& body,
                           SceneCache& scenes, const bool& late)
    : cameras_(std::move(cameras)), body_(body), scenes_(scenes), late_(late) {}

void CameraDevice::step(const StepTime& t) {
  if (!cameras_->due(t.t_ns)) return;
  const auto s = body_.state();
  cameras_->capture_due(t.t_ns, scenes_.at(t.t_ns), render::Pose{s.p_world_m, s.q_world_body},
                        late_);
}

PayloadDevice::PayloadDevice(std::unique_ptr<MavPayload> payload, double step_s)
    : payload_(std::move(payload)), step_s_(step_s) {}

std::vector<Device*> MavDevices::all() const {
  std::vector<Device*> out;
  for (Device* d : {static_cast<Device*>(feet.get()), static_cast<Device*>(payload.get()),
                    static_cast<Device*>(cameras.get()), static_cast<Device*>(fc.get())}) {
    if (d) out.push_back(d);
  }
  return out;
}

void DeviceSchedule::add(Device& device) {
  by_stage_.push_back(&device);
  std::stable_sort(by_stage_.begin(), by_stage_.end(),
                   [](const Device* a, const Device* b) { return a->stage() < b->stage(); });
  by_step_.push_back(&device);
  std::stable_sort(by_step_.begin(), by_step_.end(), [](const Device* a, const Device* b) {
    return step_rank(a->stage()) < step_rank(b->stage());
  });
}

void DeviceSchedule::step(const StepTime& t) {
  for (Device* d : by_step_) d->step(t);
}

void DeviceSchedule::write_outputs(std::int64_t t_ns) {
  for (Device* d : by_stage_) d->write_outputs(t_ns);
}

void DeviceSchedule::receive(std::int64_t t_ns) {
  for (Device* d : by_stage_) d->receive(t_ns);
}

}  // namespace rig::app
