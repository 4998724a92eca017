#pragma once
// A non-blocking UDP socket bound to loopback unless configured otherwise.

#include <netinet/in.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "firmware_bridge/transport/file_descriptor.hpp"

namespace firmware_bridge::transport {

//! An IPv4 address and port.
struct UdpAddress {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;

  //! Throws std::invalid_argument for a host that is not a numeric IPv4 address.
  sockaddr_in to_sockaddr() const;
  static UdpAddress from_sockaddr(const sockaddr_in& address);
  std::string to_string() const;
  bool operator==(const UdpAddress&) const = default;
};

struct UdpEndpointStats {
  std::uint64_t datagrams_sent = 0;
  std::uint64_t datagrams_received = 0;
  std::uint64_t send_failures = 0;  //!< the kernel refused (no listener: ECONNREFUSED, full buffer)
  std::uint64_t truncated = 0;      //!< datagrams larger than the receive buffer
};

class UdpEndpoint {
 public:
  //! Binds to `local` (port 0 picks a free port); throws std::system_error naming the address.
  explicit UdpEndpoint(const UdpAddress& local = {});

  int fd() const { return fd_.get(); }
  //! The bound address with the actual port.
  const UdpAddress& local_address() const { return local_; }

  //! Sends one datagram; false (counted) when the kernel refuses it.
  bool send_to(const UdpAddress& destination, std::span<const std::uint8_t> payload);
  //! Receives one datagram into `buffer`; nullopt when none is waiting. Sets
  //! `from` when given. A datagram larger than `buffer` is counted as
  //! truncated and its size returned as the full length it had.
  std::optional<std::size_t> receive(std::span<std::uint8_t> buffer, UdpAddress* from = nullptr);

  const UdpEndpointStats& stats() const { return stats_; }

 private:
  FileDescriptor fd_;
  UdpAddress local_;
  UdpEndpointStats stats_;
};

}  // namespace firmware_bridge::transport
