#include "rig/faults/fault_schedule.hpp"

#include <algorithm>
#include <set>

namespace rig::faults {

using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;

namespace {

// Keys every entry may carry besides its kind's parameters.
const std::vector<std::string> kCommonKeys = {"device", "kind",       "at_s",
                                              "when",   "duration_s", "description"};

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

std::string device_choices(const FaultKindInfo& k, const std::vector<std::string>& vehicles) {
  std::vector<std::string> out;
  for (const auto d : k.devices) {
    if (d.find('/') != std::string_view::npos) {
      out.emplace_back(d);
    } else {
      for (const auto& v : vehicles) out.push_back(v + "/" + std::string(d));
    }
  }
  return join(out);
}

Eigen::Vector3d vector3(const ParameterNode& node, const std::string& key, double limit) {
  const auto v = node.numbers(key, 3);
  for (double x : v) {
    if (std::abs(x) > limit) node.fail(key, "three numbers within +-" + std::to_string(limit));
  }
  return {v[0], v[1], v[2]};
}

SerialDirection direction(const ParameterNode& node) {
  if (!node.has("direction")) return SerialDirection::both;
  const auto d = node.choice("direction", {"both", "to_driver", "from_driver"});
  return d == "to_driver"     ? SerialDirection::to_driver
         : d == "from_driver" ? SerialDirection::from_driver
                              : SerialDirection::both;
}

StuckState stuck_state(const ParameterNode& node) {
  return node.choice("state", {"open", "closed"}) == "open" ? StuckState::open : StuckState::closed;
}

FaultParameters load_parameters(FaultKind kind, const ParameterNode& n) {
  FaultParameters p;
  switch (kind) {
    case FaultKind::gnss_drift_scale:
      p.scale = n.number("scale", 0.0, 100.0);
      break;
    case FaultKind::gnss_jump:
      p.offset_ned_m = vector3(n, "offset_ned_m", 10000.0);
      break;
    case FaultKind::baro_drift_ramp:
      p.rate_m_s = n.number("rate_m_s", -10.0, 10.0);
      break;
    case FaultKind::foot_switch_stuck: {
      const auto node = n.child("switches");
      if (!node.is_sequence() || node.size() == 0)
        n.fail("switches", "a list of switch indices 0-7");
      for (std::size_t i = 0; i < node.size(); ++i) {
        const double v = node.element(i).as_number();
        if (v != static_cast<int>(v) || v < 0 || v > 7) n.fail("switches", "switch indices 0-7");
        p.switch_mask = static_cast<std::uint8_t>(p.switch_mask | (1u << static_cast<int>(v)));
      }
      p.state = stuck_state(n);
      break;
    }
    case FaultKind::rod_switch_stuck:
      p.state = stuck_state(n);
      break;
    case FaultKind::weak_magnet:
      p.force_scale = n.number("force_scale", 0.0, 1.0);
      break;
    case FaultKind::serial_byte_loss:
    case FaultKind::serial_corruption:
      p.probability = n.number("probability", 0.0, 1.0);
      p.direction = direction(n);
      break;
    case FaultKind::serial_latency:
      p.latency_s = n.number("latency_s", 0.0, 10.0);
      p.direction = direction(n);
      break;
    case FaultKind::radio_loss:
      p.probability = n.number("probability", 0.0, 1.0);
      break;
    case FaultKind::radio_latency:
      p.latency_s = n.number("latency_s", 0.0, 10.0);
      break;
    case FaultKind::motor_failure:
      p.rotor = static_cast<int>(n.integer("rotor", 0, 3));
      p.thrust_scale = n.number("thrust_scale", 0.0, 1.0);
      break;
    case FaultKind::wind_gust:
      p.gust_world_m_s = vector3(n, "gust_world_m_s", 30.0);
      p.rise_time_s = n.number("rise_time_s", 0.0, 600.0);
      break;
    case FaultKind::compass_failsafe:
      if (n.has("field_gauss")) p.field_gauss = n.number("field_gauss", 0.0, 10.0);
      break;
    case FaultKind::camera_disconnect:
      p.camera = n.text("camera");
      if (p.camera.empty())
        n.fail("camera", "the name of a camera the MAV carries (models/cameras/roles.yaml)");
      break;
    case FaultKind::gnss_outage:
    case FaultKind::lidar_sunlight:
    case FaultKind::lidar_no_return:
    case FaultKind::serial_disconnect:
    case FaultKind::can_bus_off:
    case FaultKind::radio_partition:
      break;  // no parameters
  }
  return p;
}

Fault load_fault(const scenario::FaultEntry& entry, const scenario::Scenario& scenario,
                 const std::vector<std::string>& vehicles) {
  const ParameterNode& n = entry.node;
  Fault f;
  f.where = n.where();
  f.node = n;
  f.device = entry.device;
  const auto kind = kind_from_string(entry.kind);
  if (!kind) n.fail("kind", "one of the fault kinds " + valid_kinds_text());
  f.kind = *kind;
  const FaultKindInfo& k = info(f.kind);

  // Keys: the common ones and the kind's parameters, nothing else.
  std::vector<std::string> allowed = kCommonKeys;
  for (const auto p : k.parameters) allowed.emplace_back(p);
  for (const auto& key : n.keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      n.fail(key, "no such key for " + std::string(k.name) + " (keys: " + join(allowed) + ")");
    }
  }

  // Device: "<vehicle>/<device>" or a world device.
  const auto slash = f.device.find('/');
  if (slash == std::string::npos) {
    n.fail("device", "a device of " + std::string(k.name) + ": " + device_choices(k, vehicles));
  }
  const std::string owner = f.device.substr(0, slash);
  if (owner == "world") {
    f.device_name = f.device;
  } else {
    if (std::find(vehicles.begin(), vehicles.end(), owner) == vehicles.end()) {
      n.fail("device", "a vehicle id of this scenario (" + join(vehicles) +
                           ") or world/..., then "
                           "a device of " +
                           std::string(k.name) + ": " + device_choices(k, vehicles));
    }
    f.vehicle = owner;
    f.device_name = f.device.substr(slash + 1);
  }
  if (std::find(k.devices.begin(), k.devices.end(), f.device_name) == k.devices.end()) {
    n.fail("device",
           "a device " + std::string(k.name) + " acts on: " + device_choices(k, vehicles));
  }
  if (k.needs_realistic_sensors && scenario.sensors != scenario::SensorMode::realistic) {
    n.fail("kind",
           "a kind that acts on the sensor error models only with `sensors: realistic` "
           "at the top of the scenario (it has ideal sensors)");
  }

  // Start: a time or a condition, exactly one.
  if (n.has("at_s") == n.has("when"))
    n.fail("at_s", "exactly one of at_s (a time) or when (a condition)");
  if (n.has("at_s")) {
    f.start.at_s = n.number("at_s", 0.0, 1.0e6);
  } else {
    const auto w = n.child("when");
    if (!w.is_map()) n.fail("when", "a map such as {height_above_m: 6}");
    for (const auto& key : w.keys()) {
      if (key != "height_above_m" && key != "height_below_m" && key != "vehicle") {
        w.fail(key, "a condition key: height_above_m, height_below_m or vehicle");
      }
    }
    if (w.has("height_above_m") == w.has("height_below_m")) {
      w.fail("height_above_m", "exactly one of height_above_m or height_below_m");
    }
    if (w.has("height_above_m")) f.start.height_above_m = w.number("height_above_m", -100.0, 1.0e4);
    if (w.has("height_below_m")) f.start.height_below_m = w.number("height_below_m", -100.0, 1.0e4);
    f.start.vehicle = f.vehicle;
    if (w.has("vehicle")) {
      f.start.vehicle = w.text("vehicle");
      if (std::find(vehicles.begin(), vehicles.end(), f.start.vehicle) == vehicles.end()) {
        w.fail("vehicle", "a vehicle id of this scenario (" + join(vehicles) + ")");
      }
    }
    if (f.start.vehicle.empty()) {
      w.fail("vehicle", "the vehicle whose height the condition reads (" + join(vehicles) +
                            "): a world device has none of its own");
    }
  }
  if (n.has("duration_s")) f.duration_s = n.number("duration_s", 1e-6, 1.0e6);
  f.parameters = load_parameters(f.kind, n);
  return f;
}

}  // namespace

std::string_view to_string(FaultPhase phase) {
  return phase == FaultPhase::start ? "start" : "end";
}

FaultSchedule FaultSchedule::load(const scenario::Scenario& scenario) {
  std::vector<std::string> vehicles;
  for (const auto& v : scenario.vehicles) vehicles.push_back(v.id);
  FaultSchedule s;
  for (const auto& entry : scenario.faults)
    s.faults_.push_back(load_fault(entry, scenario, vehicles));
  s.states_.resize(s.faults_.size());
  return s;
}

Fault FaultSchedule::validate(const scenario::FaultEntry& entry,
                              const scenario::Scenario& scenario) {
  std::vector<std::string> vehicles;
  for (const auto& v : scenario.vehicles) vehicles.push_back(v.id);
  return load_fault(entry, scenario, vehicles);
}

std::size_t FaultSchedule::add(Fault fault) {
  faults_.push_back(std::move(fault));
  states_.emplace_back();
  return faults_.size() - 1;
}

void FaultSchedule::check_cameras(const std::string& device,
                                  const std::vector<std::string>& cameras) const {
  for (const auto& f : faults_) {
    if (f.kind != FaultKind::camera_disconnect || f.device != device || !f.node) continue;
    if (std::find(cameras.begin(), cameras.end(), f.parameters.camera) == cameras.end())
      f.node->fail("camera", "a camera of " + f.vehicle + ": " + join(cameras));
  }
}

void FaultSchedule::emit(double t_s, std::size_t index, FaultPhase phase) {
  FaultEvent e{t_s, index, faults_[index].device, faults_[index].kind, phase};
  step_events_.push_back(e);
  history_.push_back(e);
  for (const auto& listener : listeners_) listener(e);
}

const std::vector<FaultEvent>& FaultSchedule::step(double t_s,
                                                   std::span<const VehicleHeight> heights) {
  step_events_.clear();
  auto height_of = [&](const std::string& id) -> std::optional<double> {
    for (const auto& h : heights) {
      if (h.vehicle == id) return h.height_m;
    }
    return std::nullopt;
  };
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    State& st = states_[i];
    if (st.phase != Phase::pending) continue;
    bool start = false;
    if (f.start.at_s) {
      start = t_s >= *f.start.at_s;
    } else if (const auto h = height_of(f.start.vehicle)) {
      if (f.start.height_above_m) start = *h > *f.start.height_above_m;
      if (f.start.height_below_m) {
        start = st.was_above && *h < *f.start.height_below_m;
        st.was_above = st.was_above || *h >= *f.start.height_below_m;
      }
    }
    if (!start) continue;
    st.phase = Phase::active;
    st.start_s = f.start.at_s ? *f.start.at_s : t_s;
    emit(t_s, i, FaultPhase::start);
  }
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    State& st = states_[i];
    if (st.phase != Phase::active || !f.duration_s) continue;
    if (t_s >= *st.start_s + *f.duration_s) {
      st.phase = Phase::done;
      emit(t_s, i, FaultPhase::end);
    }
  }
  return step_events_;
}

std::vector<std::size_t> FaultSchedule::active_indices() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    if (states_[i].phase == Phase::active) out.push_back(i);
  }
  return out;
}

const std::vector<FaultEvent>& FaultSchedule::finish(double t_s) {
  step_events_.clear();
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    if (states_[i].phase != Phase::active) continue;
    states_[i].phase = Phase::done;
    emit(t_s, i, FaultPhase::end);
  }
  return step_events_;
}

}  // namespace rig::faults
