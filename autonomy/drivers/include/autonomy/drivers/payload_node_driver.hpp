#pragma once
// Payload node driver: listens to the node's status and heartbeat on a CAN bus
// (udp:HOST:PORT in CI, socketcan:can0 on the aircraft), and sends the magnet
// command at command_rate_hz, so that the node's command timeout switches the
// magnet off if the autonomy goes silent. Rejected frames and sequence gaps are
// counted; the node is reported silent after no_data_timeout_s.
// Protocol: docs/protocols/payload-node.md. Parameters: models/devices/payload_node.yaml.

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/payload/payload_codec.hpp"
#include "firmware_bridge/transport/can_bus.hpp"
#include "firmware_bridge/transport/event_loop.hpp"

namespace autonomy::drivers {

struct PayloadNodeDriverConfig {
  std::string bus_address;                     //!< CanBus address
  firmware_bridge::payload::PayloadIds ids{};  //!< the node's identifiers
  double command_rate_hz = 10.0;               //!< magnet commands per second
  double no_data_timeout_s = 0.1;              //!< silent after this long without status [s]
  static PayloadNodeDriverConfig load(const firmware_bridge::params::ParameterNode& node,
                                      std::string bus_address);
};

class PayloadNodeDriver {
 public:
  using StatusCallback = std::function<void(const firmware_bridge::payload::Status&)>;
  using Clock = firmware_bridge::transport::Clock;

  //! Opens the bus (throws as open_can_bus does).
  PayloadNodeDriver(PayloadNodeDriverConfig config, StatusCallback on_status);
  ~PayloadNodeDriver();
  PayloadNodeDriver(const PayloadNodeDriver&) = delete;
  PayloadNodeDriver& operator=(const PayloadNodeDriver&) = delete;

  //! Reads the bus from `loop` and starts the periodic magnet command.
  void attach(firmware_bridge::transport::EventLoop& loop);
  void detach();

  //! The magnet state to command from now on (sent at once and then periodically).
  void set_magnet(bool on);
  bool magnet_commanded() const { return magnet_on_; }
  //! Sends one magnet command now (the periodic timer calls this).
  void send_command();
  //! Stops or resumes the periodic command (for tests of the node's timeout).
  void set_commanding(bool enabled) { commanding_ = enabled; }

  //! Drains frames waiting on the bus as received at `now`.
  void poll(Clock::time_point now);
  //! A status frame arrived within the timeout before `now`.
  bool receiving(Clock::time_point now) const;
  const std::optional<firmware_bridge::payload::Status>& last_status() const { return status_; }
  const std::optional<firmware_bridge::payload::Heartbeat>& last_heartbeat() const {
    return heartbeat_;
  }
  const firmware_bridge::payload::DecoderCounters& counters() const { return decoder_.counters(); }
  const firmware_bridge::transport::CanBusStats& bus_stats() const { return bus_->stats(); }

 private:
  PayloadNodeDriverConfig config_;
  StatusCallback on_status_;
  std::unique_ptr<firmware_bridge::transport::CanBus> bus_;
  firmware_bridge::payload::Decoder decoder_;
  firmware_bridge::transport::EventLoop* loop_ = nullptr;
  std::optional<firmware_bridge::transport::EventLoop::TimerId> timer_;
  std::optional<firmware_bridge::payload::Status> status_;
  std::optional<firmware_bridge::payload::Heartbeat> heartbeat_;
  std::optional<Clock::time_point> last_status_time_;
  std::uint8_t command_sequence_ = 0;
  bool magnet_on_ = false;
  bool commanding_ = true;
};

}  // namespace autonomy::drivers
