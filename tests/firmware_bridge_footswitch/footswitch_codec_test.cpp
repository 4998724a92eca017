// Foot-switch bridge frames: CRC check value, byte layout, fragmented input,
// corruption at every position, resynchronisation and sequence gaps.
#include "firmware_bridge/footswitch/footswitch_codec.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

namespace firmware_bridge::footswitch {
namespace {

std::vector<SwitchReport> decode_all(Decoder& d, std::span<const std::uint8_t> bytes) {
  std::vector<SwitchReport> out;
  for (const auto b : bytes) {
    if (auto r = d.push(b)) out.push_back(*r);
  }
  return out;
}

TEST(FootSwitchCrc8, StandardCheckValue) {
  // CRC-8 (poly 0x07, init 0, no reflection, no xorout) of "123456789" is 0xF4.
  const std::string s = "123456789";
  EXPECT_EQ(crc8(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size())), 0xF4);
}

TEST(FootSwitchFrame, ByteLayout) {
  const auto f = encode({0x2A, 0b1000'0101, Reason::kChange});
  EXPECT_EQ(f[0], 0xA5);
  EXPECT_EQ(f[1], 3);
  EXPECT_EQ(f[2], 0x2A);
  EXPECT_EQ(f[3], 0x85);
  EXPECT_EQ(f[4], 1);
  const std::uint8_t body[] = {3, 0x2A, 0x85, 1};
  EXPECT_EQ(f[5], crc8(body));
}

TEST(FootSwitchDecoder, RoundTripOfEveryStateByteByByte) {
  Decoder d;
  std::vector<std::uint8_t> stream;
  for (int s = 0; s < 256; ++s) {
    const auto f = encode({static_cast<std::uint8_t>(s), static_cast<std::uint8_t>(s),
                           s % 2 ? Reason::kChange : Reason::kPeriodic});
    stream.insert(stream.end(), f.begin(), f.end());
  }
  const auto out = decode_all(d, stream);
  ASSERT_EQ(out.size(), 256u);
  for (int s = 0; s < 256; ++s) {
    EXPECT_EQ(out[s].switches, s);
    EXPECT_EQ(out[s].closed(7), s >= 128);
  }
  EXPECT_EQ(d.counters().lost_frames, 0u);
  EXPECT_EQ(d.counters().skipped_bytes, 0u);
}

TEST(FootSwitchDecoder, CorruptionAtAnyBitLosesOnlyThatFrame) {
  const auto a = encode({1, 0x0F, Reason::kPeriodic});
  const auto b = encode({2, 0xF0, Reason::kChange});
  for (std::size_t byte = 0; byte < kFrameSize; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<std::uint8_t> s(a.begin(), a.end());
      s[byte] ^= static_cast<std::uint8_t>(1 << bit);
      s.insert(s.end(), b.begin(), b.end());
      Decoder d;
      const auto out = decode_all(d, s);
      ASSERT_EQ(out.size(), 1u) << byte << ":" << bit;
      EXPECT_EQ(out[0], (SwitchReport{2, 0xF0, Reason::kChange}));
    }
  }
}

TEST(FootSwitchDecoder, StartBytesInsideDataDoNotConfuseIt) {
  // Switch pattern and sequence both equal to the start byte.
  const auto f = encode({0xA5, 0xA5, Reason::kPeriodic});
  std::vector<std::uint8_t> s = {0xA5, 0xA5, 0x00};  // noise that looks like starts
  s.insert(s.end(), f.begin(), f.end());
  Decoder d;
  const auto out = decode_all(d, s);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].switches, 0xA5);
}

TEST(FootSwitchDecoder, SequenceGapsAreCountedAcrossTheWrap) {
  Decoder d;
  for (std::uint8_t seq :
       {std::uint8_t{250}, std::uint8_t{251}, std::uint8_t{254}, std::uint8_t{1}}) {
    const auto f = encode({seq, 0, Reason::kPeriodic});
    decode_all(d, f);
  }
  EXPECT_EQ(d.counters().frames, 4u);
  EXPECT_EQ(d.counters().lost_frames, 2u + 2u);  // 252, 253 and 255, 0
}

TEST(FootSwitchDecoder, UnknownReasonWithGoodCrcIsCountedNotReported) {
  auto f = encode({1, 0, Reason::kPeriodic});
  f[4] = 7;
  f[5] = crc8(std::span(f).subspan(1, 4));
  Decoder d;
  EXPECT_TRUE(decode_all(d, f).empty());
  EXPECT_EQ(d.counters().bad_reason, 1u);
}

TEST(FootSwitchDecoder, RandomNoiseThenFramesRecovers) {
  std::mt19937_64 rng(42);
  std::vector<std::uint8_t> s;
  for (int i = 0; i < 100000; ++i) s.push_back(static_cast<std::uint8_t>(rng()));
  Decoder d;
  decode_all(d, s);  // must not crash; a few chance frames are possible
  const auto f = encode({9, 0x3C, Reason::kChange});
  std::vector<std::uint8_t> good(3 * kFrameSize);
  for (std::size_t i = 0; i < good.size(); ++i) good[i] = f[i % kFrameSize];
  const auto out = decode_all(d, good);
  ASSERT_GE(out.size(), 2u);  // a partial frame from noise may swallow the first
  EXPECT_EQ(out.back().switches, 0x3C);
}

}  // namespace
}  // namespace firmware_bridge::footswitch
