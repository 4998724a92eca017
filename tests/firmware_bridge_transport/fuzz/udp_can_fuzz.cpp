// libFuzzer target: CAN over UDP through real loopback sockets. The input is a
// list of datagrams, each a length byte (0..127, the rest of the byte is
// ignored) and its bytes. A raw UDP socket sends at most 64 of them to a
// `udp-hub:` bus with one `udp:` node on it; both drain their sockets. What the
// hub accepts it relays to the node, which must receive exactly those frames
// (64 small datagrams stay well inside a loopback socket's buffer).
#include <poll.h>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <span>
#include <vector>

#include "firmware_bridge/transport/can_bus.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"

namespace transport = firmware_bridge::transport;

namespace {

// A loopback port nobody uses now (the kernel's pick for a socket closed at once).
transport::UdpAddress free_address() {
  return transport::UdpEndpoint(transport::UdpAddress{"127.0.0.1", 0}).local_address();
}

struct Bus {
  transport::UdpAddress hub_address = free_address();
  std::unique_ptr<transport::CanBus> hub =
      transport::open_can_bus("udp-hub:" + hub_address.to_string());
  std::unique_ptr<transport::CanBus> node =
      transport::open_can_bus("udp:" + hub_address.to_string());
  transport::UdpEndpoint sender;
};

// Receives until `want` datagrams were taken (counted by `taken`); loopback
// delivery is immediate in practice, the bounded polls cover the rest.
std::vector<transport::CanFrame> drain(transport::CanBus& bus, std::uint64_t want,
                                       std::uint64_t (*taken)(const transport::CanBus&)) {
  std::vector<transport::CanFrame> frames;
  const std::uint64_t start = taken(bus);
  for (int waits = 0; waits < 200;) {
    while (auto f = bus.receive()) frames.push_back(*f);
    if (taken(bus) - start >= want) break;
    pollfd p{bus.fd(), POLLIN, 0};
    if (::poll(&p, 1, 5) == 0) ++waits;
  }
  return frames;
}

std::uint64_t datagrams(const transport::CanBus& bus) {
  return bus.stats().frames_received + bus.stats().malformed;
}
std::uint64_t frames(const transport::CanBus& bus) {
  return bus.stats().frames_received;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Bus bus;
  int sent = 0;
  std::uint64_t non_empty = 0;
  for (std::size_t at = 0; at < size && sent < 64; ++sent) {
    const std::size_t n = std::min<std::size_t>(data[at] & 0x7F, size - at - 1);
    if (!bus.sender.send_to(bus.hub_address, std::span(data + at + 1, n))) std::abort();
    non_empty += n > 0;  // empty datagrams are announcements, counted nowhere
    at += 1 + n;
  }
  const auto at_hub = drain(*bus.hub, non_empty, datagrams);
  const auto at_node = drain(*bus.node, at_hub.size(), frames);
  if (at_node != at_hub) std::abort();
  std::array<std::uint8_t, 64> sink{};
  while (bus.sender.receive(sink)) {
  }
  return 0;
}
