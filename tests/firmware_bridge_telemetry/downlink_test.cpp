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
  const auto detections = rng() % (kMaxDownlinkDetections + 1);
  for (std::size_t i = 0; i < detections; ++i) {
    m.detections.push_back({static_cast<int>(rng() % 2),
                            std::abs(u(rng)),
                            {u(rng), u(rng)},
                            std::abs(u(rng)) / 100,
                            rng() % 2 == 0});
  }
  if (rng() % 2) m.height_offset_m = u(rng) / 100;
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

// Found by fuzz_downlink: a sequence number beyond 2^64 as a double overflowed
// the cast to uint64 (undefined behaviour). Integers above 2^53 are not exact
// as JSON doubles, so they are refused like negative ones.
TEST(Downlink, SequenceNumbersBeyondExactDoublesAreRefused) {
  std::mt19937_64 rng(2);
  const std::string good = encode(random_message(rng));
  const auto at = good.find("\"seq\":") + 6;
  const auto end = good.find(',', at);
  for (const char* seq : {"18446744073709551615", "1e300", "-1", "0.5", "9007199254740993"}) {
    std::string bad = good;
    bad.replace(at, end - at, seq);
    std::string error;
    EXPECT_FALSE(decode_downlink(bytes(bad), &error)) << bad;
    EXPECT_EQ(error, "seq: expected a non-negative integer") << bad;
  }
}

TEST(Downlink, CarriesOnlyTheNewestDetections) {
  std::mt19937_64 rng(3);
  auto m = random_message(rng);
  m.detections.clear();
  for (int i = 0; i < 40; ++i) m.detections.push_back({0, 0.025 * i, {1.0 * i, 0}, 0.9, true});
  const auto back = decode_downlink(bytes(encode(m)));
  ASSERT_TRUE(back);
  ASSERT_EQ(back->detections.size(), kMaxDownlinkDetections);
  EXPECT_EQ(back->detections.front(), m.detections[40 - kMaxDownlinkDetections]);
  EXPECT_EQ(back->detections.back(), m.detections.back());
}

TEST(Downlink, MalformedDetectionsNameTheField) {
  std::mt19937_64 rng(4);
  auto m = random_message(rng);
  m.detections = {{1, 2.5, {3, 4}, 0.9, false}};
  const std::string good = encode(m);
  std::string error;
  auto bad = good;
  bad.replace(bad.find("\"camera\":1"), 10, "\"camera\":-1");
  EXPECT_FALSE(decode_downlink(bytes(bad), &error));
  EXPECT_EQ(error, "detections.camera: expected an integer 0..255");
  bad = good;
  bad.replace(bad.find("\"tracking\":false"), 16, "\"tracking\":0");
  EXPECT_FALSE(decode_downlink(bytes(bad), &error));
  EXPECT_EQ(error, "detections.tracking: expected true or false");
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
