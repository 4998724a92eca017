// CRC16/CRC32 of the DJI OPEN frame against the spec's check values and the
// "no final XOR" property (a CRC run over an intact frame yields 0).
#include "firmware_bridge/dji/crc.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string_view>
#include <vector>

namespace firmware_bridge::dji {
namespace {

std::vector<std::uint8_t> bytes_of(std::string_view s) {
  return {s.begin(), s.end()};
}

TEST(DjiCrc, CheckValuesOf123456789) {
  const auto b = bytes_of("123456789");
  EXPECT_EQ(crc16(b), 0x2752);
  EXPECT_EQ(crc32(b), 0xE4D9DC14U);
}

TEST(DjiCrc, ContinuesAcrossChunks) {
  const auto b = bytes_of("123456789");
  const std::span<const std::uint8_t> all(b);
  EXPECT_EQ(crc16(all.subspan(4), crc16(all.first(4))), 0x2752);
  EXPECT_EQ(crc32(all.subspan(7), crc32(all.first(7))), 0xE4D9DC14U);
}

TEST(DjiCrc, AppendingTheCrcGivesZero) {
  auto b = bytes_of("any header bytes");
  const std::uint16_t c = crc16(b);
  b.push_back(static_cast<std::uint8_t>(c));
  b.push_back(static_cast<std::uint8_t>(c >> 8));
  EXPECT_EQ(crc16(b), 0);
  auto d = bytes_of("a longer body for the thirty-two bit one");
  const std::uint32_t c32 = crc32(d);
  for (int i = 0; i < 4; ++i) d.push_back(static_cast<std::uint8_t>(c32 >> (8 * i)));
  EXPECT_EQ(crc32(d), 0U);
}

// The definition bit by bit (shift right, XOR the reflected polynomial when the
// bit falling out is set): independent of both table and slicing code.
std::uint32_t crc32_bitwise(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) crc = (crc & 1U) ? (crc >> 1) ^ 0xEDB88320U : crc >> 1;
  }
  return crc;
}
std::uint16_t crc16_bitwise(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>(crc ^ b);
    for (int i = 0; i < 8; ++i) {
      crc = static_cast<std::uint16_t>((crc & 1U) ? (crc >> 1) ^ 0xA001U : crc >> 1);
    }
  }
  return crc;
}

TEST(DjiCrc, MatchesTheBitwiseDefinitionAtEveryLengthAndAlignment) {
  std::mt19937_64 rng(3);
  std::vector<std::uint8_t> buf(300);
  for (auto& b : buf) b = static_cast<std::uint8_t>(rng());
  for (std::size_t offset = 0; offset < 8; ++offset) {
    for (std::size_t len = 0; len + offset <= buf.size(); len += 1 + len / 16) {
      const std::span<const std::uint8_t> s(buf.data() + offset, len);
      ASSERT_EQ(crc32(s), crc32_bitwise(s, kCrc32Init)) << offset << "+" << len;
      ASSERT_EQ(crc16(s), crc16_bitwise(s, kCrc16Init)) << offset << "+" << len;
    }
  }
}

TEST(DjiCrc, EmptyInputIsTheSeed) {
  EXPECT_EQ(crc16({}), kCrc16Init);
  EXPECT_EQ(crc32({}), kCrc32Init);
}

}  // namespace
}  // namespace firmware_bridge::dji
