#include "firmware_bridge/transport/udp_endpoint.hpp"

#include <arpa/inet.h>
#include <sys/socket.h>

#include <array>
#include <cerrno>
#include <stdexcept>

namespace firmware_bridge::transport {

sockaddr_in UdpAddress::to_sockaddr() const {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  if (::inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1) {
    throw std::invalid_argument("UDP address '" + host + "': expected a numeric IPv4 host");
  }
  return address;
}

UdpAddress UdpAddress::from_sockaddr(const sockaddr_in& address) {
  std::array<char, INET_ADDRSTRLEN> text{};
  ::inet_ntop(AF_INET, &address.sin_addr, text.data(), text.size());
  return UdpAddress{text.data(), ntohs(address.sin_port)};
}

std::string UdpAddress::to_string() const {
  return host + ":" + std::to_string(port);
}

UdpEndpoint::UdpEndpoint(const UdpAddress& local)
    : fd_(::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0)) {
  if (!fd_) throw errno_error("socket(UDP)");
  const sockaddr_in address = local.to_sockaddr();
  if (::bind(fd_.get(), reinterpret_cast<const sockaddr*>(&address), sizeof address) < 0) {
    throw errno_error("bind UDP " + local.to_string());
  }
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  ::getsockname(fd_.get(), reinterpret_cast<sockaddr*>(&bound), &length);
  local_ = UdpAddress::from_sockaddr(bound);
}

bool UdpEndpoint::send_to(const UdpAddress& destination, std::span<const std::uint8_t> payload) {
  const sockaddr_in address = destination.to_sockaddr();
  const ssize_t n = ::sendto(fd_.get(), payload.data(), payload.size(), MSG_NOSIGNAL,
                             reinterpret_cast<const sockaddr*>(&address), sizeof address);
  if (n < 0 || static_cast<std::size_t>(n) != payload.size()) {
    ++stats_.send_failures;
    return false;
  }
  ++stats_.datagrams_sent;
  return true;
}

std::optional<std::size_t> UdpEndpoint::receive(std::span<std::uint8_t> buffer, UdpAddress* from) {
  for (;;) {
    sockaddr_in source{};
    socklen_t length = sizeof source;
    // MSG_TRUNC makes recvfrom return the datagram's real length.
    const ssize_t n = ::recvfrom(fd_.get(), buffer.data(), buffer.size(), MSG_TRUNC,
                                 reinterpret_cast<sockaddr*>(&source), &length);
    if (n < 0) {
      // ECONNREFUSED reports an earlier send to a closed port; it is not a datagram.
      if (errno == EINTR || errno == ECONNREFUSED) continue;
      return std::nullopt;
    }
    ++stats_.datagrams_received;
    if (static_cast<std::size_t>(n) > buffer.size()) ++stats_.truncated;
    if (from) *from = UdpAddress::from_sockaddr(source);
    return static_cast<std::size_t>(n);
  }
}

}  // namespace firmware_bridge::transport
