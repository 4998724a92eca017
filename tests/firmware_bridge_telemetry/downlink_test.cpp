#include "firmware_bridge/telemetry/downlink.hpp"

#include <gtest/gtest.h>

#include <random>

namespace firmware_bridge::telemetry {
namespace {

std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

DownlinkMessage random_message(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-100, 100);
  DownlinkMessage m;
  m.vehicle = "mav" + std::to_string(rng() % 3 + 1);
  m.seq = rng() % 100000;
  m.t_fc_s = std::abs(u(rng));
  m.mission_state = "approach";
  m.p_world_m = {u(rng), u(rng), u(rng)};
  m.v_world_m_s = {u(rng), u(rng), u(rng)};
  m.yaw_rad = u(rng) / 50;
  m.setpoint = {u(rng) / 200, u(rng) / 200, u(rng) / 50, u(rng) / 100};
  if (rng() % 2) m.target = DownlinkTarget{{u(rng), u(rng)}, {u(rng), u(rng)}, rng() % 2 == 0};
  if (rng() % 2) m.events = {"first_detection", "landing_decision"};
  return m;
}

TEST(Downlink, RoundTripsRandomMessagesExactly) {
  std::mt19937_64 rng(99);
  for (int i = 0; i < 2000; ++i) {
    const auto m = random_message(rng);
    std::string error;
    const auto back = decode_downlink(bytes(encode(m)), &error);
    ASSERT_TRUE(back) << error;
    EXPECT_EQ(*back, m) << encode(m);  // JSON doubles round-trip exactly (shortest repr)
  }
}

TEST(Downlink, MalformedDatagramsNameTheField) {
  std::string error;
  EXPECT_FALSE(decode_downlink(bytes("{not json"), &error));
  EXPECT_EQ(error, "datagram: not valid JSON");
  std::mt19937_64 rng(1);
  auto m = random_message(rng);
  std::string good = encode(m);
  auto bad = good;
  bad.replace(bad.find("\"p_world_m\""), 11, "\"p_wrld_m\"");
  EXPECT_FALSE(decode_downlink(bytes(bad), &error));
  EXPECT_EQ(error, "p_world_m: missing");
  EXPECT_FALSE(decode_downlink(bytes(R"({"type":"downlink","version":2})"), &error));
  EXPECT_EQ(error, "version: expected 1");
  EXPECT_FALSE(decode_downlink(bytes("[1,2,3]"), &error));
  EXPECT_EQ(error, "datagram: expected a JSON object");
}

TEST(Downlink, RandomBytesNeverDecodeAndNeverCrash) {
  std::mt19937_64 rng(5);
  std::vector<std::uint8_t> junk(300);
  for (int i = 0; i < 5000; ++i) {
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    EXPECT_FALSE(decode_downlink(std::span(junk).first(rng() % junk.size())));
  }
}

}  // namespace
}  // namespace firmware_bridge::telemetry
