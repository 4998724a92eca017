// AES-256-ECB through libcrypto against FIPS-197 appendix C.3, and the app-key
// parser.
#include "firmware_bridge/dji/aes.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace firmware_bridge::dji {
namespace {

std::vector<std::uint8_t> hex(std::string_view h) {
  std::vector<std::uint8_t> out;
  for (std::size_t i = 0; i + 1 < h.size(); i += 2) {
    out.push_back(static_cast<std::uint8_t>(std::stoi(std::string(h.substr(i, 2)), nullptr, 16)));
  }
  return out;
}

TEST(DjiAes, Fips197AppendixC3) {
  const auto key =
      parse_app_key("000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f");
  ASSERT_TRUE(key);
  AesEcb aes(*key);
  const auto plain = hex("00112233445566778899aabbccddeeff");
  std::vector<std::uint8_t> out(16);
  ASSERT_TRUE(aes.encrypt(plain, out));
  EXPECT_EQ(out, hex("8ea2b7ca516745bfeafc49904b496089"));
  std::vector<std::uint8_t> back(16);
  ASSERT_TRUE(aes.decrypt(out, back));
  EXPECT_EQ(back, plain);
}

TEST(DjiAes, EcbEncryptsEachBlockAlone) {
  const auto key = parse_app_key(std::string(64, 'A'));
  ASSERT_TRUE(key);
  AesEcb aes(*key);
  std::vector<std::uint8_t> two(32, 0x5A);
  std::vector<std::uint8_t> out(32);
  ASSERT_TRUE(
      aes.encrypt(two, two.size() ? std::span<std::uint8_t>(out) : std::span<std::uint8_t>{}));
  EXPECT_TRUE(std::equal(out.begin(), out.begin() + 16, out.begin() + 16));
  ASSERT_TRUE(aes.encrypt(two, two));  // in place
  EXPECT_EQ(two, out);
}

TEST(DjiAes, RejectsPartialBlocks) {
  AesEcb aes(AppKey{});
  std::vector<std::uint8_t> b(15);
  EXPECT_FALSE(aes.encrypt(b, b));
  EXPECT_FALSE(aes.decrypt(b, b));
}

TEST(DjiAes, AppKeyNeeds64HexDigits) {
  EXPECT_FALSE(parse_app_key("00"));
  EXPECT_FALSE(parse_app_key(std::string(63, '0') + "g"));
  EXPECT_FALSE(parse_app_key(std::string(65, '0')));
  const auto k = parse_app_key(std::string(62, '0') + "fF");
  ASSERT_TRUE(k);
  EXPECT_EQ((*k)[31], 0xFF);
}

}  // namespace
}  // namespace firmware_bridge::dji
