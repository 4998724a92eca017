// CAN over UDP on loopback (what CI uses) and SocketCAN where the kernel has it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/socket.h>

#include <random>
#include <thread>

#include "firmware_bridge/transport/can_bus.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"
#include "firmware_bridge/transport/uri.hpp"

namespace firmware_bridge::transport {
namespace {

using namespace std::chrono_literals;

std::optional<CanFrame> receive_within(CanBus& bus, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end) {
    if (auto f = bus.receive()) return f;
    std::this_thread::sleep_for(1ms);
  }
  return std::nullopt;
}

// A hub on a free port: bind port 0 through a plain endpoint to learn one, then reuse it.
std::uint16_t free_udp_port() {
  return UdpEndpoint(UdpAddress{"127.0.0.1", 0}).local_address().port;
}

struct UdpBus {
  std::uint16_t port = free_udp_port();
  std::unique_ptr<CanBus> hub = open_can_bus("udp-hub:127.0.0.1:" + std::to_string(port));
  std::unique_ptr<CanBus> node = open_can_bus("udp:127.0.0.1:" + std::to_string(port));
};

TEST(UdpCan, RoundTripStandardAndExtendedIdsAllLengths) {
  UdpBus bus;
  std::mt19937 rng(17);
  int checked = 0;
  for (bool extended : {false, true}) {
    for (std::uint8_t dlc = 0; dlc <= 8; ++dlc) {
      CanFrame f{
          .id = extended ? 0x1ABCDEF0u + dlc : 0x700u + dlc, .extended = extended, .dlc = dlc};
      for (std::size_t i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(rng());
      ASSERT_TRUE(bus.node->send(f));
      const auto at_hub = receive_within(*bus.hub, 1000ms);
      ASSERT_TRUE(at_hub) << "node to hub, dlc " << int(dlc);
      EXPECT_EQ(*at_hub, f);
      ASSERT_TRUE(bus.hub->send(f));
      const auto at_node = receive_within(*bus.node, 1000ms);
      ASSERT_TRUE(at_node) << "hub to node, dlc " << int(dlc);
      EXPECT_EQ(*at_node, f);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 18);
  EXPECT_EQ(bus.hub->stats().malformed, 0u);
}

TEST(UdpCan, HubRelaysBetweenNodesLikeABus) {
  UdpBus bus;
  auto third = open_can_bus("udp:127.0.0.1:" + std::to_string(bus.port));
  // Both nodes announce themselves on open; let the hub hear them.
  EXPECT_FALSE(receive_within(*bus.hub, 50ms));
  const CanFrame f{.id = 0x42, .dlc = 1, .data = {9}};
  ASSERT_TRUE(bus.node->send(f));
  ASSERT_TRUE(receive_within(*bus.hub, 1000ms));  // the hub relays while it receives
  const auto heard = receive_within(*third, 1000ms);
  ASSERT_TRUE(heard);
  EXPECT_EQ(*heard, f);
}

TEST(UdpCan, MalformedDatagramsAreCountedAndDropped) {
  UdpBus bus;
  UdpEndpoint rogue;
  const UdpAddress hub{"127.0.0.1", bus.port};
  const std::vector<std::uint8_t> short_one(5, 1);
  std::vector<std::uint8_t> bad_dlc(16, 0);
  bad_dlc[4] = 12;
  const std::vector<std::uint8_t> too_long(40, 0);
  rogue.send_to(hub, short_one);
  rogue.send_to(hub, bad_dlc);
  rogue.send_to(hub, too_long);
  const CanFrame good{.id = 0x10, .dlc = 2, .data = {1, 2}};
  rogue.send_to(hub, encode_can_frame(good));
  const auto f = receive_within(*bus.hub, 1000ms);
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, good);  // the good frame after the bad ones still arrives
  EXPECT_EQ(bus.hub->stats().malformed, 3u);
  EXPECT_EQ(bus.hub->stats().malformed_by_reason.at("wrong_size"), 2u);
  EXPECT_EQ(bus.hub->stats().malformed_by_reason.at("bad_dlc"), 1u);
}

TEST(UdpCan, FiltersSelectIdsAndFormat) {
  UdpBus bus;
  bus.node->set_filters({{.id = 0x100, .mask = 0x700, .extended = false}});
  EXPECT_FALSE(receive_within(*bus.hub, 50ms));  // hub learns the node
  bus.hub->send(CanFrame{.id = 0x200, .dlc = 0});
  bus.hub->send(CanFrame{.id = 0x105, .extended = true, .dlc = 0});
  bus.hub->send(CanFrame{.id = 0x1FF, .dlc = 0});
  const auto f = receive_within(*bus.node, 1000ms);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->id, 0x1FFu);
  EXPECT_FALSE(f->extended);
  EXPECT_EQ(bus.node->stats().frames_filtered, 2u);
}

TEST(UdpCan, InvalidFramesAreNotSent) {
  UdpBus bus;
  EXPECT_FALSE(bus.node->send(CanFrame{.id = 0x800, .dlc = 0}));
  EXPECT_FALSE(bus.node->send(CanFrame{.id = 1, .dlc = 9}));
  EXPECT_EQ(bus.node->stats().send_failures, 2u);
}

TEST(CanBusAddress, BadAddressesAreRejectedClearly) {
  EXPECT_THROW(open_can_bus("tcp:127.0.0.1:5"), UriError);
  EXPECT_THROW(open_can_bus("can0"), UriError);
}

TEST(SocketCan, RoundTripOnVcan) {
  std::string why;
  if (!socketcan_available(&why)) GTEST_SKIP() << "SocketCAN test skipped: " << why;
  std::unique_ptr<CanBus> a, b;
  try {
    a = open_can_bus("socketcan:vcan0");
    b = open_can_bus("socketcan:vcan0");
  } catch (const std::system_error& e) {
    GTEST_SKIP() << "SocketCAN test skipped: " << e.what();
  }
  const CanFrame f{.id = 0x1234567, .extended = true, .dlc = 3, .data = {1, 2, 3}};
  ASSERT_TRUE(a->send(f));
  const auto got = receive_within(*b, 1000ms);
  ASSERT_TRUE(got);
  EXPECT_EQ(*got, f);
}

TEST(SocketCan, MissingKernelSupportIsReportedByName) {
  std::string why;
  if (socketcan_available(&why)) GTEST_SKIP() << "this kernel has SocketCAN; nothing to report";
  EXPECT_THAT(why, ::testing::HasSubstr("CONFIG_CAN"));
  try {
    open_can_bus("socketcan:can0");
    FAIL() << "opening SocketCAN succeeded on a kernel without it";
  } catch (const std::system_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("can-raw"));
  }
}

}  // namespace
}  // namespace firmware_bridge::transport
