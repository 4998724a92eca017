// The radio relay: delivery only at period boundaries with the latency rounded
// up to whole periods (at least one), loss statistics against the binomial law
// with a seed, per-link generators (one link's traffic does not shift
// another's losses), identical deliveries for the same seed, faults (extra
// loss, latency, partition), routes to a UDP listener and to a local node, and
// datagrams read from real loopback sockets.
#include "rig/devices/radio_relay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <system_error>

namespace rig::devices {
namespace {

namespace transport = firmware_bridge::transport;
constexpr std::int64_t kPeriodNs = 20'000'000;

std::vector<std::uint8_t> payload(int i) {
  const std::string s = "datagram " + std::to_string(i);
  return {s.begin(), s.end()};
}

struct Delivery {
  std::int64_t t_ns;
  std::string from;
  std::string text;
  bool operator==(const Delivery&) const = default;
};

// A relay with a sending node "a" inside the rig and local receivers "b", "c".
struct LocalNet {
  explicit LocalNet(RadioParams p, std::uint64_t seed = 1) : relay(p, seed, kPeriodNs) {
    relay.add_local_endpoint("a", nullptr);
    for (const char* name : {"b", "c"}) {
      relay.add_local_endpoint(
          name, [this, to = std::string(name)](std::int64_t t, const std::string& from,
                                               std::span<const std::uint8_t> d) {
            got[to].push_back({t, from, std::string(d.begin(), d.end())});
          });
    }
    relay.add_route("a", "b");
    relay.add_route("a", "c");
  }
  RadioRelay relay;
  std::map<std::string, std::vector<Delivery>> got;
};

TEST(RadioRelay, DeliversAtPeriodBoundariesWithLatencyRoundedUpToPeriods) {
  for (const auto& [latency_s, periods] :
       std::vector<std::pair<double, std::int64_t>>{{0.0, 1}, {0.02, 1}, {0.021, 2}, {0.1, 5}}) {
    LocalNet net({.latency_s = latency_s});
    net.relay.send("a", payload(0), 3 * kPeriodNs);
    // Stamped between boundaries: counts from the next boundary.
    net.relay.send("a", payload(1), 3 * kPeriodNs + 7'000'000);
    for (std::int64_t k = 3; k <= 12; ++k) {
      // Deliver at sub-period steps too: nothing may arrive off the grid.
      net.relay.deliver(k * kPeriodNs);
      net.relay.deliver(k * kPeriodNs + 10'000'000);
    }
    ASSERT_EQ(net.got["b"].size(), 2u) << latency_s;
    EXPECT_EQ(net.got["b"][0].t_ns, (3 + periods) * kPeriodNs) << latency_s;
    EXPECT_EQ(net.got["b"][1].t_ns, (4 + periods) * kPeriodNs) << latency_s;
    EXPECT_EQ(net.got["b"][0].text, "datagram 0");
    EXPECT_EQ(net.got["b"][0].from, "a");
    EXPECT_EQ(net.got["c"], net.got["b"]);
    EXPECT_EQ(net.relay.in_flight(), 0u);
  }
}

TEST(RadioRelay, NothingArrivesBeforeItsBoundary) {
  LocalNet net({.latency_s = 0.05});  // three periods
  net.relay.send("a", payload(0), 0);
  net.relay.deliver(2 * kPeriodNs + kPeriodNs - 1);
  EXPECT_TRUE(net.got["b"].empty());
  net.relay.deliver(3 * kPeriodNs);
  EXPECT_EQ(net.got["b"].size(), 1u);
}

TEST(RadioRelay, LossFollowsTheBinomialLawPerReceiver) {
  const int n = 20000;
  const double p = 0.2;
  LocalNet net({.latency_s = 0.0, .loss_probability = p, .queue_limit = 100000}, 42);
  for (int i = 0; i < n; ++i) net.relay.send("a", payload(i), i * kPeriodNs);
  net.relay.deliver(std::int64_t{n + 2} * kPeriodNs);
  const double sigma = std::sqrt(n * p * (1 - p));  // 56.6 datagrams
  for (const char* to : {"b", "c"}) {
    const double lost = n - static_cast<double>(net.got[to].size());
    EXPECT_NEAR(lost, n * p, 4 * sigma) << to;
  }
  // Each receiver draws for itself: the two loss patterns differ.
  EXPECT_NE(net.got["b"], net.got["c"]);
  const auto counters = net.relay.link_counters();
  ASSERT_EQ(counters.size(), 2u);
  EXPECT_EQ(counters[0].sent, static_cast<std::uint64_t>(n));
  EXPECT_EQ(counters[0].lost + counters[0].delivered, static_cast<std::uint64_t>(n));
}

TEST(RadioRelay, SameSeedSameDeliveriesOtherSeedOthers) {
  auto run = [](std::uint64_t seed) {
    LocalNet net({.latency_s = 0.03, .loss_probability = 0.3}, seed);
    for (int i = 0; i < 500; ++i) {
      net.relay.send("a", payload(i), i * kPeriodNs / 3);
      net.relay.deliver(i * kPeriodNs / 3 / kPeriodNs * kPeriodNs);
    }
    net.relay.deliver(1000 * kPeriodNs);
    return net.got;
  };
  EXPECT_EQ(run(7), run(7));
  EXPECT_NE(run(7), run(8));
}

TEST(RadioRelay, OneLinksTrafficDoesNotShiftAnothersLosses) {
  // Link a->b sees the same losses whether or not a second sender floods b.
  auto run = [](bool flood) {
    RadioRelay relay({.latency_s = 0.0, .loss_probability = 0.5}, 3, kPeriodNs);
    std::vector<std::string> got;
    relay.add_local_endpoint("a", nullptr);
    relay.add_local_endpoint("x", nullptr);
    relay.add_local_endpoint(
        "b", [&](std::int64_t, const std::string& from, std::span<const std::uint8_t> d) {
          if (from == "a") got.emplace_back(d.begin(), d.end());
        });
    relay.add_route("a", "b");
    relay.add_route("x", "b");
    for (int i = 0; i < 300; ++i) {
      if (flood) relay.send("x", payload(-i), i * kPeriodNs);
      relay.send("a", payload(i), i * kPeriodNs);
    }
    relay.deliver(400 * kPeriodNs);
    return got;
  };
  EXPECT_EQ(run(false), run(true));
}

TEST(RadioRelay, FaultsAddLossLatencyAndPartition) {
  LocalNet net({.latency_s = 0.02});
  net.relay.set_faults("c", {.partitioned = true});
  net.relay.set_faults("", {.latency_s = 0.04});  // every link: 3 periods in all
  net.relay.send("a", payload(0), 0);
  net.relay.deliver(2 * kPeriodNs);
  EXPECT_TRUE(net.got["b"].empty());
  net.relay.deliver(3 * kPeriodNs);
  ASSERT_EQ(net.got["b"].size(), 1u);
  EXPECT_TRUE(net.got["c"].empty());
  EXPECT_EQ(net.relay.link_counters()[1].partitioned, 1u);
  // Lift the partition, make b's link lose everything.
  net.relay.set_faults("c", {});
  net.relay.set_faults("", {});
  net.relay.set_faults("b", {.loss_probability = 1.0});
  net.relay.send("a", payload(1), 10 * kPeriodNs);
  net.relay.deliver(20 * kPeriodNs);
  EXPECT_EQ(net.got["b"].size(), 1u);
  ASSERT_EQ(net.got["c"].size(), 1u);
  EXPECT_EQ(net.got["c"][0].t_ns, 11 * kPeriodNs);
  EXPECT_EQ(net.relay.link_counters()[0].lost, 1u);
}

TEST(RadioRelay, QueueLimitDropsAndCounts) {
  LocalNet net({.latency_s = 1.0, .queue_limit = 10});
  for (int i = 0; i < 15; ++i) net.relay.send("a", payload(i), 0);
  EXPECT_EQ(net.relay.link_counters()[0].overflow, 5u);
  net.relay.deliver(100 * kPeriodNs);
  EXPECT_EQ(net.got["b"].size(), 10u);
}

TEST(RadioRelay, CarriesRealDatagramsBetweenLoopbackSockets) {
  transport::UdpEndpoint sender_socket;    // a program that sends to its port at the relay
  transport::UdpEndpoint listener_socket;  // a program listening for what it hears
  RadioRelay relay({.latency_s = 0.02}, 5, kPeriodNs);
  relay.add_endpoint("sender", std::nullopt);
  relay.add_endpoint("listener", listener_socket.local_address());
  std::vector<std::string> ground;
  relay.add_local_endpoint("ground",
                           [&](std::int64_t, const std::string&, std::span<const std::uint8_t> d) {
                             ground.emplace_back(d.begin(), d.end());
                           });
  relay.add_route("sender", "listener");
  relay.add_route("sender", "ground");
  relay.add_route("listener", "ground");
  for (int i = 0; i < 3; ++i)
    ASSERT_TRUE(sender_socket.send_to(relay.port_of("sender"), payload(i)));
  ASSERT_TRUE(listener_socket.send_to(relay.port_of("listener"), payload(9)));
  relay.receive(0);  // loopback UDP is queued by the time sendto returns
  relay.deliver(kPeriodNs);
  ASSERT_EQ(ground.size(), 4u);
  EXPECT_EQ(ground[0], "datagram 0");
  EXPECT_EQ(ground[3], "datagram 9");
  std::array<std::uint8_t, 256> buffer{};
  transport::UdpAddress from;
  for (int i = 0; i < 3; ++i) {
    const auto n = listener_socket.receive(buffer, &from);
    ASSERT_TRUE(n) << i;
    EXPECT_EQ(std::string(buffer.begin(), buffer.begin() + static_cast<long>(*n)),
              "datagram " + std::to_string(i));
    EXPECT_EQ(from, relay.port_of("listener"));  // replies go back through the relay
  }
  EXPECT_FALSE(listener_socket.receive(buffer));
  const auto nodes = relay.endpoint_counters();
  EXPECT_EQ(nodes[0].transmitted, 3u);
  EXPECT_EQ(nodes[1].transmitted, 1u);
}

TEST(RadioRelay, ParametersLoadFromTheModelsAndRejectUnknownKeys) {
  using firmware_bridge::params::ParameterNode;
  const auto p = RadioParams::load(ParameterNode::load_file(
      std::filesystem::path(HILRIG_TEST_SOURCE_DIR) / "models/devices/radio.yaml"));
  EXPECT_DOUBLE_EQ(p.latency_s, 0.02);
  const auto over =
      RadioParams::load(ParameterNode::load_text("{loss_probability: 0.1}", "scenario.yaml"), p);
  EXPECT_DOUBLE_EQ(over.loss_probability, 0.1);
  EXPECT_DOUBLE_EQ(over.latency_s, 0.02);
  try {
    RadioParams::load(ParameterNode::load_text("{latency: 0.1}", "scenario.yaml"));
    FAIL() << "an unknown key loaded";
  } catch (const firmware_bridge::params::ParameterError& e) {
    EXPECT_NE(
        std::string(e.what()).find("scenario.yaml:1: latency: expected one of the radio keys"),
        std::string::npos)
        << e.what();
  }
}

// A restarted `rig serve` asks for the ports of its earlier device map.
TEST(RadioRelay, AnEndpointBindsTheRequestedPortAndATakenOneThrowsAddingNothing) {
  RadioRelay relay(RadioParams{}, 1, kPeriodNs);
  const std::uint16_t free_port = transport::UdpEndpoint().local_address().port;
  relay.add_endpoint("mav1", std::nullopt, free_port);
  EXPECT_EQ(relay.port_of("mav1").port, free_port);
  EXPECT_EQ(relay.port_of("mav1").host, "127.0.0.1");
  EXPECT_THROW(relay.add_endpoint("mav2", std::nullopt, free_port), std::system_error);
  EXPECT_THROW((void)relay.port_of("mav2"), std::invalid_argument) << "a half-added node";
  relay.add_endpoint("mav2", std::nullopt);  // a free one instead
  EXPECT_NE(relay.port_of("mav2").port, free_port);
}

}  // namespace
}  // namespace rig::devices
