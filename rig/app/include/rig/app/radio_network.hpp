#pragma once
// The radio side of a run: the relay (rig/devices/radio_relay.hpp) every UDP
// datagram crosses, the rig's ground station on it (the downlink the run
// scores and records), and, with `basestation: true`, the base station: an
// emulated GNSS receiver on a pty at the surveyed antenna position (the
// arena's shared atmospheric error on it with `sensors: realistic`) and the
// `basestation` program as a child process with a generated configuration,
// whose corrections the relay carries to every MAV.
//
// The run session calls it at fixed points of its period, which is what keeps
// lockstep deterministic:
//   step(t)               every physics step: the receiver's epochs onto its line
//   write_outputs(t)      at the boundary, before the FC broadcasts: the GNSS line,
//                         then the relay's deliveries due by t
//   wait_for_basestation  lockstep: once the epoch that starts a broadcast period
//                         has crossed the line, wait (bounded) for that broadcast
//   receive(t)            after the replies: stamp what arrived with t
//
// Files: RUN/devices/basestation/gnss (pty), RUN/basestation.yaml, RUN/logs/basestation.log.

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "firmware_bridge/field_frame/field_frame.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"
#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "rig/app/device.hpp"
#include "rig/devices/gnss_receiver_emulator.hpp"
#include "rig/devices/radio_relay.hpp"
#include "rig/scenario/scenario.hpp"
#include "rig/sensors/gnss_error.hpp"
#include "rig/supervisor/child_process.hpp"

namespace rig::app {

//! The relay's node names.
inline constexpr const char* kGroundNode = "ground";
inline constexpr const char* kBasestationNode = "basestation";

struct RadioNetworkSetup {
  std::filesystem::path models_dir{};  //!< models/
  std::filesystem::path out_dir{};     //!< the run folder
  std::string arena{};                 //!< models/arenas/<arena>.yaml
  //! The seed of each random source by name: "radio/relay", "basestation/gnss/receiver",
  //! "basestation/gnss/line".
  std::function<std::uint64_t(std::string_view name)> seed_for{};
  std::int64_t period_ns = 20'000'000;  //!< the control period: the relay's delivery grid
  std::optional<firmware_bridge::params::ParameterNode> radio_override{};  //!< scenario `radio:`
  bool basestation = false;  //!< scenario `basestation: true`
  //! The arena's shared atmosphere (realistic sensors), or none: the receiver reports truth.
  sensors::GnssAtmosphericError* atmosphere = nullptr;
  //! Relay ports to bind where free, by "<mav>/downlink" (a restarted `rig serve` keeps
  //! the ports of its devices.json); the others get a free port.
  std::map<std::string, std::uint16_t> preferred_udp_ports{};
};

struct BasestationCounters {
  std::uint64_t epochs = 0;               //!< GNSS epochs written to its line
  std::uint64_t broadcasts_expected = 0;  //!< epochs that start a broadcast period
  std::uint64_t broadcasts_waited = 0;    //!< lockstep waits that ended with the broadcast
  std::uint64_t broadcasts_missed = 0;    //!< lockstep waits that timed out
};

class RadioNetwork final : public Device {
 public:
  RadioNetwork(RadioNetworkSetup setup, const firmware_bridge::field_frame::FieldFrame& field);
  ~RadioNetwork() override;

  //! A MAV on the radio: its downlink reaches the ground, the corrections reach it.
  void add_mav(const std::string& id);
  //! Where the MAV's autonomy sends its downlink (its port at the relay).
  std::uint16_t downlink_port(const std::string& id) const;
  //! Where its autonomy listens for corrections; none without a base station.
  std::optional<std::uint16_t> corrections_port(const std::string& id) const;

  //! Writes RUN/basestation.yaml and starts the program (no-op without a base station).
  void start_basestation(const std::filesystem::path& binary);
  //! SIGTERM, then SIGKILL after `grace`; records its exit.
  void stop_basestation(std::chrono::milliseconds grace);
  //! The base station's exit, once it has ended (polls).
  std::optional<supervisor::ExitStatus> basestation_exit();

  DeviceStage stage() const override { return DeviceStage::radio; }
  void step(const StepTime& t) override;
  void write_outputs(std::int64_t t_ns) override;
  //! Lockstep: waits up to `timeout` for the broadcast the station owes; true if none owed or it
  //! came.
  bool wait_for_basestation(std::int64_t t_ns, std::chrono::nanoseconds timeout);
  void receive(std::int64_t t_ns) override;
  //! The downlink datagrams delivered to the ground since the last call, in order.
  std::vector<std::vector<std::uint8_t>> take_downlink();

  devices::RadioRelay& relay() { return *relay_; }
  bool has_basestation() const { return basestation_ != nullptr; }
  //! The pty of the base station's receiver (for the device map), if any.
  std::optional<std::filesystem::path> basestation_gnss_link() const;
  //! result.json's "radio" object: links, nodes, base-station counters.
  nlohmann::json summary() const;

 private:
  struct Basestation;
  RadioNetworkSetup setup_;
  const firmware_bridge::field_frame::FieldFrame& field_;
  std::unique_ptr<devices::RadioRelay> relay_;
  std::vector<std::string> mavs_;
  std::vector<std::uint16_t> corrections_ports_;
  std::vector<std::vector<std::uint8_t>> downlink_;
  std::unique_ptr<Basestation> basestation_;
};

}  // namespace rig::app
