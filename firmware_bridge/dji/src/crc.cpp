#include "firmware_bridge/dji/crc.hpp"

#include <array>

#include "firmware_bridge/bytes/crc32.hpp"

namespace firmware_bridge::dji {
namespace {

// The CRC16 table built at compile time from the reflected polynomial, so there
// is no 256-entry literal to mistype. CRC32 is the register update of the shared
// CRC-32 (firmware_bridge/bytes) with DJI's seed and no final XOR.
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

}  // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>((crc >> 8) ^ kTable16[(crc ^ b) & 0xFFU]);
  }
  return crc;
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc) {
  return bytes::crc32_update(crc, bytes);
}

}  // namespace firmware_bridge::dji
