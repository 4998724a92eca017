#pragma once
// An RFC 4648 base64 decoder written for the tests, independent of the encoder
// under test (rig/record/foxglove_image.hpp), for round trips of image messages.
#include <cstdint>
#include <string>
#include <vector>

namespace rig::record::testing {

inline std::vector<std::uint8_t> base64_decode(const std::string& s) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    if (c == '=') break;
    acc = (acc << 6) | static_cast<std::uint32_t>(alphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<std::uint8_t>((acc >> bits) & 0xFF));
    }
  }
  return out;
}

}  // namespace rig::record::testing
