#pragma once
// CRC-32 over the reflected polynomial 0x04C11DB7 (table 0xEDB88320), slicing-by-8.
//
//   crc32_update(reg, bytes)  the bare register update reg = (reg >> 8) ^ T[(reg ^ b) & 0xFF],
//                             no initial value and no final XOR: the engine of every variant
//                             of this polynomial (the DJI OPEN frame seeds it with 0x3AA3 and
//                             skips the final XOR, firmware_bridge/dji/crc.hpp).
//   Crc32, crc32(bytes)       CRC-32/ISO-HDLC (IEEE 802.3, zlib, PNG, MCAP, our camera frame
//                             header): init 0xFFFFFFFF, final XOR 0xFFFFFFFF;
//                             check value crc32("123456789") == 0xCBF43926.

#include <cstdint>
#include <span>
#include <string_view>

namespace firmware_bridge::bytes {

//! The register after feeding `bytes` to register value `reg` (no init, no final XOR).
std::uint32_t crc32_update(std::uint32_t reg, std::span<const std::uint8_t> bytes);

//! Incremental CRC-32/ISO-HDLC; feed bytes with update(), read the result with value().
class Crc32 {
 public:
  //! Adds `bytes` to the running checksum.
  void update(std::span<const std::uint8_t> bytes) { reg_ = crc32_update(reg_, bytes); }
  //! Adds the bytes of `text` to the running checksum.
  void update(std::string_view text) {
    update({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
  }
  //! The CRC of everything fed so far (does not reset).
  std::uint32_t value() const { return reg_ ^ 0xFFFFFFFFu; }

 private:
  std::uint32_t reg_ = 0xFFFFFFFFu;
};

//! One-shot CRC-32/ISO-HDLC of `bytes`.
inline std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  return crc32_update(0xFFFFFFFFu, bytes) ^ 0xFFFFFFFFu;
}
//! One-shot CRC-32/ISO-HDLC of the bytes of `text`.
inline std::uint32_t crc32(std::string_view text) {
  return crc32({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()});
}

}  // namespace firmware_bridge::bytes
