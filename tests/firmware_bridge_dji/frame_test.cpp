// Frame encoding against the spec's byte-exact vectors, the encrypted layout
// (LEN and PADDING rules, CRCs over ciphertext) and the encoder's limits.
#include "firmware_bridge/dji/frame.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "firmware_bridge/dji/aes.hpp"
#include "firmware_bridge/dji/crc.hpp"
#include "firmware_bridge/dji/messages.hpp"
#include "firmware_bridge/dji/parser.hpp"

namespace firmware_bridge::dji {
namespace {

std::vector<std::uint8_t> hex(std::string_view h) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i < h.size();) {
    if (h[i] == ' ') {
      ++i;
      continue;
    }
    out.push_back(static_cast<std::uint8_t>(std::stoi(std::string(h.substr(i, 2)), nullptr, 16)));
    i += 2;
  }
  return out;
}

std::vector<std::uint8_t> vec(const FrameBytes& f) {
  return {f.view().begin(), f.view().end()};
}

TEST(DjiFrame, VersionQueryVector) {
  const auto f = make_message(FrameHeader{2, false, Encryption::none, 1}, VersionQuery{});
  EXPECT_EQ(vec(f), hex("aa 13 00 02 00 00 00 00 01 00 01 ee 00 00 00 67 1a cc 54"));
}

TEST(DjiFrame, ObtainControlVector) {
  const auto f =
      make_message(FrameHeader{2, false, Encryption::none, 5}, ControlAuthorityRequest{true});
  EXPECT_EQ(vec(f), hex("aa 13 00 02 00 00 00 00 05 00 03 2e 01 00 01 b3 d9 cb da"));
}

TEST(DjiFrame, ObtainControlAckVector) {
  const auto f = make_ack_code(FrameHeader{2, false, Encryption::none, 5},
                               static_cast<std::uint16_t>(ControlAuthorityAck::obtained));
  EXPECT_EQ(vec(f), hex("aa 12 00 22 00 00 00 00 05 00 2f 7c 02 00 a3 8c 9a 5e"));
}

TEST(DjiFrame, BothCrcsOfAnIntactFrameAreZero) {
  const auto f = make_message(FrameHeader{7, false, Encryption::none, 0xBEEF}, ArmRequest{true});
  EXPECT_EQ(crc16(f.view().first(kHeaderSize)), 0);
  EXPECT_EQ(crc32(f.view()), 0U);
}

TEST(DjiFrame, HeaderOnlyFrameHasNoCrc32) {
  const auto f = make_frame(FrameHeader{1, true, Encryption::none, 3}, {});
  ASSERT_EQ(f.size, kHeaderSize);
  EXPECT_EQ(f.bytes[1], 12);
  EXPECT_EQ(crc16(f.view()), 0);
}

TEST(DjiFrame, EncryptedLayoutFollowsThePaddingRule) {
  const auto key =
      parse_app_key("000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f");
  AesEcb aes(*key);
  for (std::size_t w = 1; w <= 40; ++w) {
    std::vector<std::uint8_t> data(w);
    for (std::size_t i = 0; i < w; ++i) data[i] = static_cast<std::uint8_t>(i * 7 + w);
    const auto f = make_frame(FrameHeader{3, false, Encryption::aes, 9}, data, &aes);
    const std::size_t pad = 16 - (w % 16);
    ASSERT_EQ(f.size, 12 + w + pad + 4) << "w=" << w;
    EXPECT_EQ(f.bytes[1] | ((f.bytes[2] & 0x03) << 8), static_cast<int>(f.size));
    EXPECT_EQ(f.bytes[4] & 0x1F, static_cast<int>(pad & 0x1F));
    EXPECT_EQ(f.bytes[4] >> 5, 1);
    EXPECT_EQ(crc32(f.view()), 0U);
    // The data on the wire is ciphertext: decrypting it gives data + zero padding.
    std::vector<std::uint8_t> plain(w + pad);
    ASSERT_TRUE(aes.decrypt(f.view().subspan(12, w + pad), plain));
    EXPECT_TRUE(std::equal(data.begin(), data.end(), plain.begin()));
  }
}

TEST(DjiFrame, EncoderRefusesWhatTheWireCannotCarry) {
  std::vector<std::uint8_t> big(kMaxDataSize + 1);
  EXPECT_EQ(make_frame(FrameHeader{}, big).size, 0U);
  std::vector<std::uint8_t> max(kMaxDataSize);
  EXPECT_EQ(make_frame(FrameHeader{}, max).size, kMaxFrameSize);
  EXPECT_EQ(make_frame(FrameHeader{32, false, Encryption::none, 0}, max).size, 0U);
  EXPECT_EQ(make_frame(FrameHeader{0, false, Encryption::aes, 0}, max).size, 0U) << "no cipher";
  std::array<std::uint8_t, 20> small{};
  std::vector<std::uint8_t> data(10);
  EXPECT_EQ(encode_frame(FrameHeader{}, data, small), 0U);
}

}  // namespace
}  // namespace firmware_bridge::dji
