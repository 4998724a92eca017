#include "firmware_bridge/dji/crc.hpp"

#include <array>

namespace firmware_bridge::dji {
namespace {

// Tables built at compile time from the reflected polynomials, so there is no
// 256-entry literal to mistype.
template <typename T>
constexpr std::array<T, 256> make_table(T reflected_poly) {
  std::array<T, 256> table{};
  for (unsigned i = 0; i < 256; ++i) {
    T c = static_cast<T>(i);
    for (int bit = 0; bit < 8; ++bit) {
      c = (c & 1U) ? static_cast<T>((c >> 1) ^ reflected_poly) : static_cast<T>(c >> 1);
    }
    table[i] = c;
  }
  return table;
}

constexpr auto kTable16 = make_table<std::uint16_t>(0xA001);
constexpr auto kTable32 = make_table<std::uint32_t>(0xEDB88320U);

// Slicing-by-8 tables for CRC32: S[k][i] is the register after byte i followed
// by k zero bytes, so eight bytes are folded with eight independent lookups
// instead of a chain of eight. Same CRC, about three times the throughput.
constexpr std::array<std::array<std::uint32_t, 256>, 8> make_slices() {
  std::array<std::array<std::uint32_t, 256>, 8> s{};
  s[0] = kTable32;
  for (std::size_t k = 1; k < 8; ++k) {
    for (std::size_t i = 0; i < 256; ++i)
      s[k][i] = (s[k - 1][i] >> 8) ^ kTable32[s[k - 1][i] & 0xFFU];
  }
  return s;
}
constexpr auto kSlices = make_slices();

std::uint32_t load_le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

}  // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>((crc >> 8) ^ kTable16[(crc ^ b) & 0xFFU]);
  }
  return crc;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  const std::uint8_t* p = bytes.data();
  std::size_t n = bytes.size();
  for (; n >= 8; n -= 8, p += 8) {
    const std::uint32_t lo = load_le32(p) ^ crc;
    const std::uint32_t hi = load_le32(p + 4);
    crc = kSlices[7][lo & 0xFFU] ^ kSlices[6][(lo >> 8) & 0xFFU] ^ kSlices[5][(lo >> 16) & 0xFFU] ^
          kSlices[4][lo >> 24] ^ kSlices[3][hi & 0xFFU] ^ kSlices[2][(hi >> 8) & 0xFFU] ^
          kSlices[1][(hi >> 16) & 0xFFU] ^ kSlices[0][hi >> 24];
  }
  for (; n > 0; --n, ++p) crc = (crc >> 8) ^ kTable32[(crc ^ *p) & 0xFFU];
  return crc;
}

}  // namespace firmware_bridge::dji
