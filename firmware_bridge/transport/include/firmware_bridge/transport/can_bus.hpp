#pragma once
// A CAN bus interface with backends chosen by address:
//
//   socketcan:can0          Linux SocketCAN raw socket (PF_CAN, CAN_RAW) on the interface
//   udp:127.0.0.1:29536     a node on a CAN-over-UDP bus whose hub listens there
//   udp-hub:127.0.0.1:29536 the hub itself (the rig side): binds the address and
//                           relays every frame from one node to all other nodes
//
// Over UDP each datagram is one 16-byte frame in the layout of `struct
// can_frame` (see can_frame.hpp). A node announces itself to the hub with an
// empty datagram when it opens and whenever it sends; the hub forgets nothing
// (a bus has few nodes). Malformed datagrams are counted by reason and dropped.

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_bridge/transport/can_frame.hpp"

namespace firmware_bridge::transport {

//! Accept frames whose (id & mask) == (filter id & mask) and whose format matches.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;  //!< 0 accepts every id
  bool extended = false;
};

struct CanBusStats {
  std::uint64_t frames_sent = 0;
  std::uint64_t frames_received = 0;
  std::uint64_t frames_filtered = 0;  //!< received but rejected by the filters
  std::uint64_t send_failures = 0;
  std::uint64_t malformed = 0;  //!< datagrams or frames that did not decode
  std::map<std::string, std::uint64_t> malformed_by_reason;
};

class CanBus {
 public:
  virtual ~CanBus() = default;
  //! Sends a valid frame; false (counted) when it cannot go out.
  virtual bool send(const CanFrame& frame) = 0;
  //! The next received frame that passes the filters; nullopt when none is waiting.
  virtual std::optional<CanFrame> receive() = 0;
  //! Readable when frames may be waiting (for an EventLoop).
  virtual int fd() const = 0;
  //! Replaces the receive filters (empty: accept everything).
  virtual void set_filters(const std::vector<CanFilter>& filters) = 0;
  //! What the bus is, as its address.
  virtual std::string describe() const = 0;
  const CanBusStats& stats() const { return stats_; }

 protected:
  void count_malformed(std::string_view reason);
  bool passes(const CanFrame& frame) const;
  std::vector<CanFilter> filters_;
  CanBusStats stats_;
};

//! Opens a bus by address; throws UriError for a bad address and
//! std::system_error (naming the interface and the missing kernel support)
//! when the backend cannot open.
std::unique_ptr<CanBus> open_can_bus(std::string_view address);

//! Whether this kernel lets us create a SocketCAN socket; `why` gets the reason when not.
bool socketcan_available(std::string* why = nullptr);

}  // namespace firmware_bridge::transport
