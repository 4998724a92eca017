#include "rig/devices/foot_switch_emulator.hpp"

#include <stdexcept>

namespace rig::devices {

namespace fs = firmware_bridge::footswitch;

FootSwitchBridgeConfig FootSwitchBridgeConfig::load(
    const firmware_bridge::params::ParameterNode& n) {
  FootSwitchBridgeConfig c;
  c.baud_rate = static_cast<std::uint32_t>(n.integer("baud_rate", 1200, 4'000'000));
  c.rate_hz = n.number("rate_hz", 0.1, 1000.0);
  c.switch_count = static_cast<int>(n.integer("switch_count", 1, 8));
  return c;
}

FootSwitchEmulator::FootSwitchEmulator(FootSwitchBridgeConfig config)
    : config_(config), mask_(static_cast<std::uint8_t>((1u << config.switch_count) - 1u)) {
  if (!(config_.rate_hz > 0.0)) throw std::invalid_argument("FootSwitchEmulator: rate_hz <= 0");
}

void FootSwitchEmulator::append(std::vector<std::uint8_t>& out, fs::Reason reason) {
  const auto f = fs::encode({sequence_++, switches_, reason});
  out.insert(out.end(), f.begin(), f.end());
  last_sent_ = switches_;
  ++frames_;
}

std::vector<std::uint8_t> FootSwitchEmulator::update(double t_s, std::uint8_t switches) {
  std::vector<std::uint8_t> out;
  switches_ = static_cast<std::uint8_t>(switches & mask_);
  const bool changed = last_sent_ && *last_sent_ != switches_;
  if (changed) append(out, fs::Reason::kChange);
  const double period_s = 1.0 / config_.rate_hz;
  if (!next_periodic_s_ || t_s >= *next_periodic_s_) {
    // A change report restarts the period, as the firmware's loop does.
    if (!changed) append(out, fs::Reason::kPeriodic);
    next_periodic_s_ = (next_periodic_s_ && t_s < *next_periodic_s_ + period_s && !changed)
                           ? *next_periodic_s_ + period_s
                           : t_s + period_s;
  } else if (changed) {
    next_periodic_s_ = t_s + period_s;
  }
  return out;
}

}  // namespace rig::devices
