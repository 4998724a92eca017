#include "rig/devices/payload_node_emulator.hpp"

#include <cmath>
#include <stdexcept>
#include <variant>

namespace rig::devices {

namespace pl = firmware_bridge::payload;

PayloadNodeConfig PayloadNodeConfig::load(const firmware_bridge::params::ParameterNode& n) {
  PayloadNodeConfig c;
  c.ids.base = static_cast<std::uint32_t>(n.integer("can_base_id", 0, 0x7F0));
  c.status_rate_hz = n.number("status_rate_hz", 0.1, 10000.0);
  c.heartbeat_rate_hz = n.number("heartbeat_rate_hz", 0.01, 1000.0);
  c.command_rate_hz = n.number("command_rate_hz", 0.1, 1000.0);
  c.command_timeout_s = n.number("command_timeout_s", 0.001, 100.0);
  c.no_data_timeout_s = n.number("no_data_timeout_s", 0.001, 100.0);
  return c;
}

PayloadNodeEmulator::PayloadNodeEmulator(PayloadNodeConfig config) : config_(config) {
  if (!(config_.status_rate_hz > 0.0) || !(config_.heartbeat_rate_hz > 0.0)) {
    throw std::invalid_argument("PayloadNodeEmulator: rates must be positive");
  }
}

void PayloadNodeEmulator::receive(double t_s, const pl::PayloadFrame& frame) {
  if (frame.id != config_.ids.magnet_command()) return;  // other traffic on the bus
  if (bus_off_) {
    ++counters_.dropped_bus_off;  // a bus-off controller hears nothing
    return;
  }
  const auto decoded = pl::decode(config_.ids, frame);
  const auto* msg = std::get_if<pl::Message>(&decoded);
  const auto* cmd = msg ? std::get_if<pl::MagnetCommand>(msg) : nullptr;
  if (!cmd) {
    ++counters_.rejected;
    return;
  }
  magnet_on_ = cmd->on;
  command_timeout_ = false;
  last_command_s_ = t_s;
  last_command_sequence_ = cmd->sequence;
  ++counters_.commands;
}

namespace {
//! True when a periodic event at `period_s` is due at `t_s`; keeps the grid.
bool due(std::optional<double>& next_s, double t_s, double period_s) {
  if (next_s && t_s < *next_s) return false;
  next_s = (next_s && t_s < *next_s + period_s) ? *next_s + period_s : t_s + period_s;
  return true;
}
}  // namespace

std::vector<pl::PayloadFrame> PayloadNodeEmulator::update(double t_s, const PayloadNodeInputs& in) {
  if (!start_s_) start_s_ = t_s;
  if (magnet_on_ && last_command_s_ && t_s - *last_command_s_ > config_.command_timeout_s) {
    magnet_on_ = false;  // fail safe: a silent autonomy must not hold the magnet on forever
    command_timeout_ = true;
    ++counters_.command_timeouts;
  }
  fresh_pending_ = fresh_pending_ || in.lidar_fresh;
  std::vector<pl::PayloadFrame> out;
  if (due(next_status_s_, t_s, 1.0 / config_.status_rate_hz)) {
    pl::Status s;
    s.sequence = status_sequence_++;
    s.rod_switch_closed = in.rod_switch_closed;
    s.magnet_on = magnet_on_;
    s.lidar_fresh = fresh_pending_;
    s.command_timeout = command_timeout_;
    s.lidar_distance_cm = in.lidar.distance_cm;
    s.lidar_status = !in.lidar_responding ? pl::LidarStatus::kNotResponding
                     : in.lidar.status == rig::sensors::LidarReturn::kNoReturn
                         ? pl::LidarStatus::kNoReturn
                         : pl::LidarStatus::kOk;
    s.last_command_sequence = last_command_sequence_;
    const auto ms = static_cast<std::uint64_t>(std::llround((t_s - *start_s_) * 1000.0));
    s.node_time_ms = static_cast<std::uint16_t>(ms & 0xffff);
    out.push_back(pl::encode_status(config_.ids, s));
    fresh_pending_ = false;
    ++counters_.status_sent;
  }
  if (due(next_heartbeat_s_, t_s, 1.0 / config_.heartbeat_rate_hz)) {
    pl::Heartbeat h;
    h.uptime_ms = static_cast<std::uint32_t>(std::llround((t_s - *start_s_) * 1000.0));
    h.state = pl::NodeState::kRunning;
    h.rx_errors = static_cast<std::uint16_t>(std::min<std::uint64_t>(counters_.rejected, 0xffff));
    out.push_back(pl::encode_heartbeat(config_.ids, h));
    ++counters_.heartbeats_sent;
  }
  if (bus_off_) {
    counters_.dropped_bus_off += out.size();
    out.clear();
  }
  return out;
}

}  // namespace rig::devices
