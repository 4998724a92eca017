// CRC16/CRC32 of the DJI OPEN frame against the spec's check values and the
// "no final XOR" property (a CRC run over an intact frame yields 0).
#include "firmware_bridge/dji/crc.hpp"

#include <gtest/gtest.h>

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

TEST(DjiCrc, EmptyInputIsTheSeed) {
  EXPECT_EQ(crc16({}), kCrc16Init);
  EXPECT_EQ(crc32({}), kCrc32Init);
}

}  // namespace
}  // namespace firmware_bridge::dji
