#pragma once
// The rig's radio relay: every UDP datagram between the base station, the
// autonomies and the rig's ground station crosses it, as the team radio would
// carry it. Each node has one loopback UDP port at the relay: what the node
// sends to that port is its transmission, and what reaches the node is sent
// from that port to the node's own listen address (or handed to a callback for
// a node inside the rig). Routes say who hears whom.
//
// Time is the rig's. receive(t) stamps every waiting datagram with t (the
// period boundary at which the rig reads it) and draws, per route, whether it
// is lost; deliver(t) sends what is due. A datagram stamped at boundary k is
// delivered at boundary k + max(1, ceil(latency / period)), so a lockstep run
// sees the same datagrams in the same periods however fast it runs. Each link
// (from, to) draws from its own generator seeded from the scenario, so one
// node's traffic never shifts another link's losses.
//
// Fault hooks: extra loss, extra latency and partition, per node or for all.
// Parameters: models/devices/radio.yaml (a scenario's `radio:` overrides).
//
//   RadioRelay relay(params, seed, 20'000'000);
//   relay.add_endpoint("basestation", std::nullopt);        // sends only
//   relay.add_endpoint("mav1", UdpAddress{"127.0.0.1", 14561});
//   relay.add_route("basestation", "mav1");
//   ... each period: relay.deliver(t_ns); ...; relay.receive(t_ns);

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"

namespace rig::devices {

struct RadioParams {
  double latency_s = 0.02;         //!< one-way latency [s]
  double loss_probability = 0.0;   //!< per datagram and receiver [1]
  std::size_t queue_limit = 4096;  //!< datagrams in flight per link
  //! Reads models/devices/radio.yaml.
  static RadioParams load(const firmware_bridge::params::ParameterNode& node);
  //! Reads a scenario's `radio:` map: the keys it has replace those of `defaults`.
  static RadioParams load(const firmware_bridge::params::ParameterNode& node,
                          const RadioParams& defaults);
};

//! Fault hooks of one node, or of the whole radio.
struct RadioFaults {
  double loss_probability = 0.0;  //!< extra loss, compounded with the others [1]
  double latency_s = 0.0;         //!< extra latency, added [s]
  bool partitioned = false;       //!< nothing crosses to or from it
  bool operator==(const RadioFaults&) const = default;
};

//! Counters of one link (from -> to).
struct RadioLinkCounters {
  std::string from{}, to{};
  std::uint64_t sent = 0;           //!< datagrams offered to the link
  std::uint64_t delivered = 0;      //!< handed to the receiver
  std::uint64_t lost = 0;           //!< drawn as lost
  std::uint64_t partitioned = 0;    //!< dropped by a partition
  std::uint64_t overflow = 0;       //!< dropped because queue_limit datagrams were in flight
  std::uint64_t send_failures = 0;  //!< the kernel refused the delivery (receiver not listening)
  std::uint64_t bytes_delivered = 0;
};

//! Counters of one node's port at the relay.
struct RadioEndpointCounters {
  std::string name{};
  std::uint64_t transmitted = 0;  //!< datagrams the node sent to its port
  std::uint64_t truncated = 0;    //!< larger than 64 KiB (never on a real radio)
};

class RadioRelay {
 public:
  //! A datagram reaching a node inside the rig, at time `t_ns`, from `from`.
  using LocalSink = std::function<void(std::int64_t t_ns, const std::string& from,
                                       std::span<const std::uint8_t> datagram)>;

  //! `period_ns`: the rig's control period, the delivery grid.
  RadioRelay(RadioParams params, std::uint64_t seed, std::int64_t period_ns);
  ~RadioRelay();
  RadioRelay(const RadioRelay&) = delete;
  RadioRelay& operator=(const RadioRelay&) = delete;

  //! A program on the radio: binds its port at the relay (loopback, `port`, 0 for a
  //! free one); deliveries go to `listen` (none: the node only sends). Throws
  //! std::system_error (e.g. `port` in use) and then adds nothing.
  void add_endpoint(const std::string& name,
                    std::optional<firmware_bridge::transport::UdpAddress> listen,
                    std::uint16_t port = 0);
  //! A node inside the rig (the ground station's scoring and recording).
  void add_local_endpoint(const std::string& name, LocalSink sink);
  //! What `from` sends reaches `to` (both added before).
  void add_route(const std::string& from, const std::string& to);
  //! Where the node `name` sends its datagrams.
  firmware_bridge::transport::UdpAddress port_of(const std::string& name) const;

  //! Reads every datagram waiting at the relay's ports (nodes in the order added)
  //! and puts it on its routes, stamped `t_ns`.
  void receive(std::int64_t t_ns);
  //! A node inside the rig sends `datagram` at `t_ns`.
  void send(const std::string& from, std::span<const std::uint8_t> datagram, std::int64_t t_ns);
  //! Delivers every datagram due at or before `t_ns`, in the order they were stamped.
  void deliver(std::int64_t t_ns);
  //! Datagrams in flight.
  std::size_t in_flight() const;

  //! Fault hooks: of one node (its links both ways) or, with "", of every link.
  void set_faults(const std::string& node, const RadioFaults& faults);
  const RadioFaults& faults(const std::string& node) const;

  std::vector<RadioLinkCounters> link_counters() const;
  std::vector<RadioEndpointCounters> endpoint_counters() const;
  const RadioParams& params() const { return params_; }

 private:
  struct Endpoint;
  struct Link;
  void transmit(std::size_t from, std::span<const std::uint8_t> datagram, std::int64_t t_ns);
  std::size_t index_of(const std::string& name) const;

  RadioParams params_;
  std::uint64_t seed_;
  std::int64_t period_ns_;
  std::vector<std::unique_ptr<Endpoint>> endpoints_;
  std::vector<std::unique_ptr<Link>> links_;
  RadioFaults all_faults_;
  std::uint64_t order_ = 0;  // stamps datagrams so equal delivery times keep their order
};

}  // namespace rig::devices
