#pragma once
// Emulated foot-switch bridge (the landing MAV's Arduino Nano): reports the
// eight foot switches at 50 Hz and at once on every change, in the frames of
// firmware_bridge/footswitch. The caller gives switch states on its clock and
// writes the returned bytes to the pty.
//
//   ctest --test-dir build -R FootSwitchEndToEnd --output-on-failure
// Parameters: models/devices/foot_switch_bridge.yaml.

#include <cstdint>
#include <optional>
#include <vector>

#include "firmware_bridge/footswitch/footswitch_codec.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::devices {

struct FootSwitchBridgeConfig {
  std::uint32_t baud_rate = 115200;  //!< line rate
  double rate_hz = 50.0;             //!< periodic report rate
  int switch_count = 8;              //!< switches wired
  //! Reads models/devices/foot_switch_bridge.yaml.
  static FootSwitchBridgeConfig load(const firmware_bridge::params::ParameterNode& node);
};

class FootSwitchEmulator {
 public:
  explicit FootSwitchEmulator(FootSwitchBridgeConfig config);
  //! The switch states at `t_s` [s] (bit i = switch i closed); returns the bytes
  //! to send now: a change frame if they changed, a periodic frame if one is due.
  std::vector<std::uint8_t> update(double t_s, std::uint8_t switches);
  std::uint64_t frames() const { return frames_; }

 private:
  void append(std::vector<std::uint8_t>& out, firmware_bridge::footswitch::Reason reason);

  FootSwitchBridgeConfig config_;
  std::uint8_t mask_;
  std::uint8_t sequence_ = 0;
  std::optional<std::uint8_t> last_sent_;
  std::uint8_t switches_ = 0;
  std::optional<double> next_periodic_s_;
  std::uint64_t frames_ = 0;
};

}  // namespace rig::devices
