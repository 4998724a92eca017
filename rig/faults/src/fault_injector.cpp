#include "rig/faults/fault_injector.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

namespace rig::faults {

namespace transport = firmware_bridge::transport;

Eigen::Vector3d gust_profile_m_s(const Eigen::Vector3d& peak, double rise_time_s,
                                 double since_start_s) {
  if (since_start_s <= 0.0) return Eigen::Vector3d::Zero();
  if (rise_time_s <= 0.0 || since_start_s >= rise_time_s) return peak;
  return peak * 0.5 * (1.0 - std::cos(std::numbers::pi * since_start_s / rise_time_s));
}

FaultInjector::FaultInjector(FaultSchedule schedule) : schedule_(std::move(schedule)) {}

void FaultInjector::add_mav(const MavFaultTargets& t) {
  if (t.body) add_vehicle(t.id, *t.body);
  if (t.magnetometer) add_magnetometer(t.id + "/fc", *t.magnetometer);
  if (t.fc_link) add_serial(t.id + "/fc", *t.fc_link);
  if (t.feet_link) add_serial(t.id + "/feet", *t.feet_link);
  if (t.foot_switches)
    add_switches(t.id + "/feet", *t.foot_switches, vehicle::Matrice100::kSwitches);
  if (t.gnss) add_gnss_receiver(t.id + "/gnss", *t.gnss);
  if (t.baro) add_barometer(t.id + "/baro", *t.baro);
}

void FaultInjector::add_serial(const std::string& device, transport::VirtualSerialDevice& link) {
  serial_[device] = &link;
}
void FaultInjector::add_magnetometer(const std::string& device,
                                     sensors::MagnetometerModel& magnetometer) {
  magnetometers_[device] = &magnetometer;
}
void FaultInjector::add_gnss_receiver(const std::string& device,
                                      sensors::GnssReceiverModel& receiver) {
  gnss_[device] = &receiver;
}
void FaultInjector::add_gnss_atmosphere(sensors::GnssAtmosphericError& atmosphere) {
  atmosphere_ = &atmosphere;
}
void FaultInjector::add_barometer(const std::string& device, sensors::BarometerModel& barometer) {
  baro_[device] = &barometer;
}
void FaultInjector::add_switches(const std::string& device, sensors::ContactSwitchBank& bank,
                                 int count) {
  switches_[device] = {&bank, count};
}
void FaultInjector::add_lidar(const std::string& device, sensors::LidarLiteModel& lidar) {
  lidar_[device] = &lidar;
}
void FaultInjector::add_payload_node(const std::string& device,
                                     devices::PayloadNodeEmulator& node) {
  payload_[device] = &node;
}
void FaultInjector::add_gripper(const std::string& device, payload::Gripper& gripper) {
  grippers_[device] = &gripper;
}
void FaultInjector::add_vehicle(const std::string& id, vehicle::Matrice100& mav) {
  vehicles_[id] = &mav;
}
void FaultInjector::add_wind(world::WindModel& wind) {
  wind_ = &wind;
}
void FaultInjector::add_radio(devices::RadioRelay& relay, const std::vector<std::string>& mav_nodes,
                              const std::string& basestation_node) {
  radio_ = &relay;
  radio_nodes_["world/radio"] = "";
  for (const auto& id : mav_nodes) radio_nodes_[id + "/radio"] = id;
  if (!basestation_node.empty()) radio_nodes_["world/basestation_radio"] = basestation_node;
}

void FaultInjector::add_cameras(const std::string& device, std::vector<CameraHook> cameras) {
  std::vector<std::string> names;
  for (const auto& c : cameras) names.push_back(c.name);
  schedule_.check_cameras(device, names);
  auto& bound = cameras_[device];
  bound.clear();
  for (auto& c : cameras) bound.push_back({std::move(c), false});
}

std::size_t FaultInjector::inject(const std::string& entry_text, const std::string& origin,
                                  const scenario::Scenario& scenario, double now_s) {
  using firmware_bridge::params::ParameterNode;
  const auto node = ParameterNode::load_text(entry_text, origin);
  if (!node.is_map())
    throw firmware_bridge::params::ParameterError(
        origin +
        ": expected one fault entry, a map such as {device: mav1/gnss, kind: "
        "gnss_outage, duration_s: 5}");
  if (!node.has("at_s") && !node.has("when")) {
    YAML::Node shared = node.yaml();  // yaml-cpp nodes share their data: this sets node's
    shared["at_s"] = now_s;
  }
  const scenario::FaultEntry entry{node.has("device") ? node.text("device") : "",
                                   node.has("kind") ? node.text("kind") : "", node};
  if (!node.has("device")) node.fail("device", "the device the fault acts on, e.g. mav1/gnss");
  if (!node.has("kind")) node.fail("kind", "a fault kind, e.g. gnss_outage");
  Fault fault = FaultSchedule::validate(entry, scenario);
  if (!bound(fault))
    node.fail("device", "a device this run has (" + fault.device + " is not emulated in it)");
  if (fault.kind == FaultKind::camera_disconnect) {
    std::vector<std::string> names;
    for (const auto& c : cameras_[fault.device]) names.push_back(c.hook.name);
    if (std::find(names.begin(), names.end(), fault.parameters.camera) == names.end())
      node.fail("camera", "a camera of " + fault.vehicle + " in this run");
  }
  return schedule_.add(std::move(fault));
}

bool FaultInjector::bound(const Fault& f) const {
  const std::string& d = f.device;
  switch (f.kind) {
    case FaultKind::gnss_drift_scale:
      return atmosphere_ != nullptr;
    case FaultKind::gnss_jump:
    case FaultKind::gnss_outage:
      return gnss_.contains(d);
    case FaultKind::baro_drift_ramp:
      return baro_.contains(d);
    case FaultKind::lidar_sunlight:
    case FaultKind::lidar_no_return:
      return lidar_.contains(d);
    case FaultKind::foot_switch_stuck:
    case FaultKind::rod_switch_stuck:
      return switches_.contains(d);
    case FaultKind::weak_magnet:
      if (f.device_name == "gripper") return grippers_.contains(d);
      return f.device_name == "feet" && vehicles_.contains(f.vehicle);
    case FaultKind::serial_byte_loss:
    case FaultKind::serial_corruption:
    case FaultKind::serial_latency:
    case FaultKind::serial_disconnect:
      return serial_.contains(d);
    case FaultKind::can_bus_off:
      return payload_.contains(d);
    case FaultKind::compass_failsafe:
      return magnetometers_.contains(d);
    case FaultKind::motor_failure:
      return vehicles_.contains(f.vehicle);
    case FaultKind::wind_gust:
      return wind_ != nullptr;
    case FaultKind::radio_loss:
    case FaultKind::radio_latency:
    case FaultKind::radio_partition:
      return radio_ != nullptr && radio_nodes_.contains(d);
    case FaultKind::camera_disconnect:
      return cameras_.contains(d);
  }
  return false;
}

std::vector<const Fault*> FaultInjector::unbound() const {
  std::vector<const Fault*> out;
  for (const auto& f : schedule_.faults()) {
    if (!bound(f)) out.push_back(&f);
  }
  return out;
}

std::vector<std::size_t> FaultInjector::active_on(const std::string& device) const {
  std::vector<std::size_t> out;
  const auto& faults = schedule_.faults();
  for (std::size_t i = 0; i < faults.size(); ++i) {
    if (faults[i].device == device && schedule_.active(i)) out.push_back(i);
  }
  return out;
}

const std::vector<FaultEvent>& FaultInjector::step(double t_s,
                                                   std::span<const VehicleHeight> heights) {
  const auto& events = schedule_.step(t_s, heights);
  std::set<std::string> touched;
  for (const auto& e : events) touched.insert(e.device);
  if (gust_active_) touched.insert("world/wind");
  for (const auto& d : touched) apply(d, t_s);
  return events;
}

// A camera is gone while any camera_disconnect on its device names it; its hook
// hears only the changes, so overlapping faults unplug it once.
void FaultInjector::apply_cameras(const std::string& device,
                                  const std::vector<std::size_t>& active) {
  const auto it = cameras_.find(device);
  if (it == cameras_.end()) return;
  const auto& faults = schedule_.faults();
  for (auto& c : it->second) {
    const bool gone = std::any_of(active.begin(), active.end(), [&](std::size_t i) {
      return faults[i].kind == FaultKind::camera_disconnect &&
             faults[i].parameters.camera == c.hook.name;
    });
    if (gone == c.gone) continue;
    c.gone = gone;
    if (c.hook.set_gone) c.hook.set_gone(gone);
  }
}

void FaultInjector::apply(const std::string& device, double t_s) {
  const auto& faults = schedule_.faults();
  const auto active = active_on(device);
  apply_cameras(device, active);
  auto any = [&](FaultKind k) {
    for (auto i : active) {
      if (faults[i].kind == k) return true;
    }
    return false;
  };

  if (const auto it = serial_.find(device); it != serial_.end()) {
    transport::LinkFaults to_driver, from_driver;
    auto add = [](transport::LinkFaults& l, const Fault& f) {
      const FaultParameters& p = f.parameters;
      if (f.kind == FaultKind::serial_byte_loss) {
        l.byte_loss_probability = 1.0 - (1.0 - l.byte_loss_probability) * (1.0 - p.probability);
      } else if (f.kind == FaultKind::serial_corruption) {
        l.byte_corruption_probability =
            1.0 - (1.0 - l.byte_corruption_probability) * (1.0 - p.probability);
      } else if (f.kind == FaultKind::serial_latency) {
        l.latency += std::chrono::nanoseconds(std::llround(p.latency_s * 1e9));
      }
    };
    for (auto i : active) {
      const SerialDirection d = faults[i].parameters.direction;
      if (d != SerialDirection::from_driver) add(to_driver, faults[i]);
      if (d != SerialDirection::to_driver) add(from_driver, faults[i]);
    }
    auto& link = *it->second;
    link.set_faults(transport::LinkDirection::to_driver, to_driver);
    link.set_faults(transport::LinkDirection::from_driver, from_driver);
    const bool hang_up = any(FaultKind::serial_disconnect);
    if (hang_up && link.connected()) link.disconnect();
    if (!hang_up && !link.connected()) link.reconnect();
  }
  if (const auto it = magnetometers_.find(device); it != magnetometers_.end()) {
    // Shielding or a magnet near the N1: an extra field along the body's down axis
    // (overlapping faults add); the N1 judges the field and may engage its failsafe.
    double down_gauss = 0.0;
    for (auto i : active) {
      if (faults[i].kind == FaultKind::compass_failsafe)
        down_gauss += faults[i].parameters.field_gauss;
    }
    it->second->set_disturbance_body_gauss(Eigen::Vector3d(0.0, 0.0, down_gauss));
  }
  if (const auto it = gnss_.find(device); it != gnss_.end()) {
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    for (auto i : active) {
      if (faults[i].kind == FaultKind::gnss_jump) offset += faults[i].parameters.offset_ned_m;
    }
    it->second->set_offset_ned_m(offset);
    it->second->set_forced_outage(any(FaultKind::gnss_outage));
  }
  if (device == "world/gnss_atmosphere" && atmosphere_) {
    double scale = 1.0;
    for (auto i : active) scale *= faults[i].parameters.scale;
    atmosphere_->set_scale(scale);
  }
  if (const auto it = baro_.find(device); it != baro_.end()) {
    double rate = 0.0;
    for (auto i : active) rate += faults[i].parameters.rate_m_s;
    it->second->set_drift_rate_m_s(rate);
  }
  if (const auto it = switches_.find(device); it != switches_.end()) {
    auto& [bank, count] = it->second;
    for (int s = 0; s < count; ++s) bank->set_fault(s, sensors::SwitchFault::kNone);
    for (auto i : active) {
      const Fault& f = faults[i];
      const auto stuck = f.parameters.state == StuckState::closed
                             ? sensors::SwitchFault::kStuckClosed
                             : sensors::SwitchFault::kStuckOpen;
      if (f.kind == FaultKind::rod_switch_stuck) bank->set_fault(0, stuck);
      if (f.kind != FaultKind::foot_switch_stuck) continue;
      for (int s = 0; s < count; ++s) {
        if (f.parameters.switch_mask & (1u << s)) bank->set_fault(s, stuck);
      }
    }
  }
  if (const auto it = lidar_.find(device); it != lidar_.end()) {
    it->second->set_sunlight(any(FaultKind::lidar_sunlight));
    it->second->set_forced_no_return(any(FaultKind::lidar_no_return));
  }
  if (const auto it = grippers_.find(device); it != grippers_.end()) {
    double scale = 1.0;
    for (auto i : active) {
      if (faults[i].kind == FaultKind::weak_magnet) scale *= faults[i].parameters.force_scale;
    }
    it->second->set_magnet_force_scale(scale);
  }
  if (const auto it = payload_.find(device); it != payload_.end()) {
    it->second->set_bus_off(any(FaultKind::can_bus_off));
  }
  const auto slash = device.find('/');
  const std::string owner = device.substr(0, slash);
  const std::string name = slash == std::string::npos ? "" : device.substr(slash + 1);
  if (const auto it = vehicles_.find(owner); it != vehicles_.end()) {
    vehicle::Matrice100& mav = *it->second;
    if (name == "motors") {
      std::array<double, 4> scale{1.0, 1.0, 1.0, 1.0};
      for (auto i : active) {
        const auto& p = faults[i].parameters;
        scale.at(static_cast<std::size_t>(p.rotor)) *= p.thrust_scale;
      }
      for (int r = 0; r < 4; ++r) mav.set_rotor_thrust_scale(r, scale[static_cast<std::size_t>(r)]);
    } else if (name == "feet") {
      double scale = 1.0;
      for (auto i : active) {
        if (faults[i].kind == FaultKind::weak_magnet) scale *= faults[i].parameters.force_scale;
      }
      mav.set_magnet_force_scale(scale);
    }
  }
  if (const auto it = radio_nodes_.find(device); it != radio_nodes_.end() && radio_) {
    devices::RadioFaults f;
    for (auto i : active) {
      const auto& p = faults[i].parameters;
      if (faults[i].kind == FaultKind::radio_loss)
        f.loss_probability = 1.0 - (1.0 - f.loss_probability) * (1.0 - p.probability);
      if (faults[i].kind == FaultKind::radio_latency) f.latency_s += p.latency_s;
      if (faults[i].kind == FaultKind::radio_partition) f.partitioned = true;
    }
    radio_->set_faults(it->second, f);
  }
  if (device == "world/wind" && wind_) {
    Eigen::Vector3d gust = Eigen::Vector3d::Zero();
    for (auto i : active) {
      const auto& p = faults[i].parameters;
      gust += gust_profile_m_s(p.gust_world_m_s, p.rise_time_s,
                               t_s - schedule_.started_at_s(i).value_or(t_s));
    }
    wind_->set_fault_gust_world_m_s(gust);
    gust_active_ = !active.empty();
  }
}

}  // namespace rig::faults
