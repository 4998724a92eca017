// CRC-32 against the published check values of CRC-32/ISO-HDLC (the CRC MCAP uses).
#include "rig/record/crc32.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace rig::record {
namespace {

TEST(Crc32, CatalogueCheckValue) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);
}

TEST(Crc32, KnownVectors) {
  EXPECT_EQ(crc32(""), 0x00000000u);
  EXPECT_EQ(crc32("a"), 0xE8B7BE43u);
  EXPECT_EQ(crc32("The quick brown fox jumps over the lazy dog"), 0x414FA339u);
}

TEST(Crc32, IncrementalEqualsOneShot) {
  std::mt19937_64 rng(7);
  std::vector<std::uint8_t> bytes(1000);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  for (std::size_t cut : {0u, 1u, 499u, 1000u}) {
    Crc32 c;
    c.update(std::span(bytes).first(cut));
    c.update(std::span(bytes).subspan(cut));
    EXPECT_EQ(c.value(), crc32(bytes)) << "cut at " << cut;
  }
}

}  // namespace
}  // namespace rig::record
