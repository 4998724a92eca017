// CRC-32 against published check values (the CRC RevEng catalogue's "123456789"
// column) and a bitwise reference on every length the slicing loop and its tail see.
#include "firmware_bridge/bytes/crc32.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace firmware_bridge::bytes {
namespace {

std::span<const std::uint8_t> as_bytes(std::string_view s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(Crc32, IsoHdlcCatalogueCheckValue) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
}

TEST(Crc32, KnownVectors) {
  EXPECT_EQ(crc32(""), 0x00000000u);
  EXPECT_EQ(crc32("a"), 0xE8B7BE43u);
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
}

TEST(Crc32, RegisterUpdateGivesTheOtherVariantsOfThePolynomial) {
  // CRC-32/JAMCRC: init 0xFFFFFFFF, no final XOR.
  EXPECT_EQ(crc32_update(0xFFFFFFFFu, as_bytes("123456789")), 0x340BC6D9u);
  // The DJI OPEN frame CRC32: init 0x3AA3, no final XOR (firmware_bridge/dji/crc.hpp).
  EXPECT_EQ(crc32_update(0x3AA3u, as_bytes("123456789")), 0xE4D9DC14u);
}

// Bitwise reference (one polynomial step per bit).
std::uint32_t crc32_bitwise(std::span<const std::uint8_t> bytes) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t b : bytes) {
    c ^= b;
    for (int bit = 0; bit < 8; ++bit) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
  }
  return c ^ 0xFFFFFFFFu;
}

TEST(Crc32, MatchesBitwiseReferenceOnEveryLength) {
  std::mt19937_64 rng(99);
  std::vector<std::uint8_t> bytes(300);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  for (std::size_t n = 0; n <= bytes.size(); ++n) {
    for (std::size_t offset : {0u, 1u, 3u}) {  // unaligned starts too
      if (offset + n > bytes.size()) continue;
      const auto part = std::span(bytes).subspan(offset, n);
      ASSERT_EQ(crc32(part), crc32_bitwise(part)) << "length " << n << " offset " << offset;
    }
  }
}

TEST(Crc32, IncrementalEqualsOneShot) {
  std::mt19937_64 rng(7);
  std::vector<std::uint8_t> bytes(1000);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  for (std::size_t cut : {0u, 1u, 7u, 499u, 1000u}) {
    Crc32 c;
    c.update(std::span(bytes).first(cut));
    c.update(std::span(bytes).subspan(cut));
    EXPECT_EQ(c.value(), crc32(bytes)) << "cut at " << cut;
  }
}

}  // namespace
}  // namespace firmware_bridge::bytes
