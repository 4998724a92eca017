// Payload node CAN frames: byte layout, round trips, rejection of bad frames.
#include "firmware_bridge/payload/payload_codec.hpp"

#include <gtest/gtest.h>

#include <random>

namespace firmware_bridge::payload {
namespace {

const PayloadIds kIds{};

TEST(PayloadStatus, ByteLayout) {
  Status s;
  s.sequence = 7;
  s.rod_switch_closed = true;
  s.magnet_on = false;
  s.lidar_fresh = true;
  s.command_timeout = true;
  s.lidar_distance_cm = 0x0123;
  s.lidar_status = LidarStatus::kNoReturn;
  s.last_command_sequence = 99;
  s.node_time_ms = 0xBEEF;
  const PayloadFrame f = encode_status(kIds, s);
  EXPECT_EQ(f.id, 0x120u);
  EXPECT_EQ(f.dlc, 8);
  const std::array<std::uint8_t, 8> expect{7, 0x0D, 0x23, 0x01, 1, 99, 0xEF, 0xBE};
  EXPECT_EQ(f.data, expect);
  const auto m = decode(kIds, f);
  ASSERT_TRUE(std::holds_alternative<Message>(m));
  EXPECT_EQ(std::get<Status>(std::get<Message>(m)), s);
}

TEST(PayloadHeartbeatAndCommand, RoundTrip) {
  const Heartbeat h{0x01020304, NodeState::kRunning, 1, 513};
  const PayloadFrame hf = encode_heartbeat(kIds, h);
  EXPECT_EQ(hf.id, 0x121u);
  EXPECT_EQ(hf.data[0], 0x04);
  EXPECT_EQ(hf.data[3], 0x01);
  EXPECT_EQ(std::get<Heartbeat>(std::get<Message>(decode(kIds, hf))), h);
  const MagnetCommand c{200, true};
  const PayloadFrame cf = encode_magnet_command(kIds, c);
  EXPECT_EQ(cf.id, 0x128u);
  EXPECT_EQ(cf.dlc, 2);
  EXPECT_EQ(std::get<MagnetCommand>(std::get<Message>(decode(kIds, cf))), c);
}

TEST(PayloadDecoder, RejectsWrongDlcReservedBitsUnknownValuesAndIds) {
  Decoder d;
  PayloadFrame f = encode_status(kIds, Status{});
  f.dlc = 7;
  EXPECT_FALSE(d.push(f));
  f = encode_status(kIds, Status{});
  f.data[1] = 0x10;
  EXPECT_FALSE(d.push(f));
  f = encode_status(kIds, Status{});
  f.data[4] = 4;
  EXPECT_FALSE(d.push(f));
  f = encode_magnet_command(kIds, {1, true});
  f.data[1] = 2;
  EXPECT_FALSE(d.push(f));
  f.id = 0x7FF;
  EXPECT_FALSE(d.push(f));
  EXPECT_EQ(d.counters().bad_dlc, 1u);
  EXPECT_EQ(d.counters().bad_value, 3u);
  EXPECT_EQ(d.counters().unknown_id, 1u);
  EXPECT_EQ(d.counters().status, 0u);
}

TEST(PayloadDecoder, CountsSequenceGaps) {
  Decoder d;
  for (std::uint8_t seq : {std::uint8_t{254}, std::uint8_t{255}, std::uint8_t{2}}) {
    Status s;
    s.sequence = seq;
    ASSERT_TRUE(d.push(encode_status(kIds, s)));
  }
  EXPECT_EQ(d.counters().lost_status, 2u);
}

TEST(PayloadDecoder, OtherBaseIdsSeparateTwoNodes) {
  const PayloadIds other{0x140};
  Decoder d(other);
  EXPECT_FALSE(d.push(encode_status(kIds, Status{})));
  EXPECT_TRUE(d.push(encode_status(other, Status{})));
}

TEST(PayloadDecoder, RandomFramesNeverCrash) {
  std::mt19937_64 rng(1);
  Decoder d;
  for (int i = 0; i < 100000; ++i) {
    PayloadFrame f;
    f.id = 0x120 + rng() % 16;
    f.dlc = static_cast<std::uint8_t>(rng() % 9);
    for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
    (void)d.push(f);
  }
  const auto& c = d.counters();
  EXPECT_EQ(c.status + c.heartbeats + c.commands + c.unknown_id + c.bad_dlc + c.bad_value, 100000u);
}

}  // namespace
}  // namespace firmware_bridge::payload
