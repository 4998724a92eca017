#pragma once
// Emulated payload node of a picking MAV (CAN): reports the gripper's rod
// switch, the electromagnet state and the LIDAR-Lite v3 at 100 Hz with a 1 Hz
// heartbeat, and obeys the magnet commands the autonomy sends at 10 Hz; after
// command_timeout_s without one it switches the magnet off and says so.
// Frames are firmware_bridge/payload's; the caller moves them over a
// transport::CanBus (udp-hub in CI, SocketCAN on the bench).
//
//   ctest --test-dir build -R PayloadNodeEndToEnd --output-on-failure
// Parameters: models/devices/payload_node.yaml.

#include <cstdint>
#include <optional>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/payload/payload_codec.hpp"
#include "rig/sensors/lidar_lite.hpp"

namespace rig::devices {

struct PayloadNodeConfig {
  firmware_bridge::payload::PayloadIds ids{};  //!< CAN identifiers
  double status_rate_hz = 100.0;               //!< status frames per second
  double heartbeat_rate_hz = 1.0;              //!< heartbeats per second
  double command_rate_hz = 10.0;               //!< magnet commands per second (driver side)
  double command_timeout_s = 0.5;              //!< magnet off after this long without a command
  double no_data_timeout_s = 0.1;              //!< driver: node silent after this long
  //! Reads models/devices/payload_node.yaml.
  static PayloadNodeConfig load(const firmware_bridge::params::ParameterNode& node);
};

//! What the node's inputs see at one instant.
struct PayloadNodeInputs {
  bool rod_switch_closed = false;  //!< gripper rod shortened
  //! The latest LIDAR reading; `lidar_fresh` when taken since the previous status.
  rig::sensors::LidarSample lidar{};
  bool lidar_fresh = false;      //!< a new LIDAR sample since the previous status
  bool lidar_responding = true;  //!< false: the sensor does not answer on I2C
};

struct PayloadNodeCounters {
  std::uint64_t status_sent = 0;       //!< status frames
  std::uint64_t heartbeats_sent = 0;   //!< heartbeats
  std::uint64_t commands = 0;          //!< magnet commands applied
  std::uint64_t rejected = 0;          //!< frames to the node it rejected (bad dlc/value)
  std::uint64_t command_timeouts = 0;  //!< times the magnet was forced off
  std::uint64_t dropped_bus_off = 0;   //!< frames made or heard while the controller was bus-off
};

class PayloadNodeEmulator {
 public:
  explicit PayloadNodeEmulator(PayloadNodeConfig config);
  //! A frame from the bus at `t_s` [s]; frames for other ids are ignored.
  void receive(double t_s, const firmware_bridge::payload::PayloadFrame& frame);
  //! Advances to `t_s` [s]; returns the frames due (status, heartbeat).
  std::vector<firmware_bridge::payload::PayloadFrame> update(double t_s,
                                                             const PayloadNodeInputs& in);
  //! Whether the electromagnet is energised (for the world's magnet physics).
  bool magnet_on() const { return magnet_on_; }
  //! Fault hook (CAN bus off): the node's CAN controller has left the bus. The
  //! node keeps running (its status sequence goes on, so the host sees the gap
  //! afterwards) but nothing it makes reaches the bus and it hears no command,
  //! so its command timeout switches the magnet off.
  void set_bus_off(bool on) { bus_off_ = on; }
  bool bus_off() const { return bus_off_; }
  const PayloadNodeCounters& counters() const { return counters_; }

 private:
  PayloadNodeConfig config_;
  std::optional<double> start_s_;
  std::optional<double> next_status_s_;
  std::optional<double> next_heartbeat_s_;
  std::optional<double> last_command_s_;
  bool magnet_on_ = false;
  bool bus_off_ = false;
  bool command_timeout_ = false;
  bool fresh_pending_ = false;
  std::uint8_t status_sequence_ = 0;
  std::uint8_t last_command_sequence_ = 0;
  PayloadNodeCounters counters_;
};

}  // namespace rig::devices
