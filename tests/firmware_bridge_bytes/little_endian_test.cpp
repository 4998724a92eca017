// Little-endian loads and stores: byte order, sign, every width, unaligned pointers.
#include "firmware_bridge/bytes/little_endian.hpp"

#include <gtest/gtest.h>

#include <array>

namespace firmware_bridge::bytes {
namespace {

TEST(LittleEndian, StoresLeastSignificantByteFirst) {
  std::array<std::uint8_t, 9> b{};
  store_le<std::uint16_t>(b.data(), 0x1234);
  EXPECT_EQ(b[0], 0x34);
  EXPECT_EQ(b[1], 0x12);
  store_le<std::uint32_t>(b.data() + 1, 0xA1B2C3D4u);  // unaligned
  EXPECT_EQ(b[0], 0x34);
  EXPECT_EQ(b[1], 0xD4);
  EXPECT_EQ(b[2], 0xC3);
  EXPECT_EQ(b[3], 0xB2);
  EXPECT_EQ(b[4], 0xA1);
  store_le<std::uint64_t>(b.data() + 1, 0x0102030405060708ull);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(b[1 + i], 8 - i) << i;
}

TEST(LittleEndian, LoadsWhatWasStored) {
  std::array<std::uint8_t, 11> b{};
  store_le<std::uint64_t>(b.data() + 3, 0xFEDCBA9876543210ull);
  EXPECT_EQ(load_le<std::uint64_t>(b.data() + 3), 0xFEDCBA9876543210ull);
  EXPECT_EQ(load_le<std::uint32_t>(b.data() + 3), 0x76543210u);
  EXPECT_EQ(load_le<std::uint16_t>(b.data() + 3), 0x3210u);
  EXPECT_EQ(load_le<std::uint8_t>(b.data() + 10), 0xFEu);
}

TEST(LittleEndian, SignedValuesRoundTripInTwosComplement) {
  std::array<std::uint8_t, 4> b{};
  store_le<std::int32_t>(b.data(), -2);
  EXPECT_EQ(b[0], 0xFE);
  EXPECT_EQ(b[3], 0xFF);
  EXPECT_EQ(load_le<std::int32_t>(b.data()), -2);
  store_le<std::int16_t>(b.data(), -32768);
  EXPECT_EQ(load_le<std::int16_t>(b.data()), -32768);
  EXPECT_EQ(load_le<std::uint16_t>(b.data()), 0x8000u);
}

TEST(LittleEndian, UsableInConstantExpressions) {
  constexpr auto value = [] {
    std::array<std::uint8_t, 4> b{};
    store_le<std::uint32_t>(b.data(), 0xCAFEF00Du);
    return load_le<std::uint32_t>(b.data());
  }();
  static_assert(value == 0xCAFEF00Du);
  EXPECT_EQ(value, 0xCAFEF00Du);
}

}  // namespace
}  // namespace firmware_bridge::bytes
