#pragma once
// CRC-32 as MCAP uses it (ISO-HDLC / IEEE 802.3): reflected polynomial
// 0xEDB88320, initial value 0xFFFFFFFF, final XOR 0xFFFFFFFF. Check value:
// crc32("123456789") == 0xCBF43926.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace rig::record {

//! Incremental CRC-32; feed bytes with update(), read the result with value().
class Crc32 {
 public:
  //! Adds `bytes` to the running checksum.
  void update(std::span<const std::uint8_t> bytes);
  //! Adds the bytes of `text` to the running checksum.
  void update(std::string_view text);
  //! The CRC of everything fed so far (does not reset).
  std::uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }

 private:
  std::uint32_t state_ = 0xFFFFFFFFu;
};

//! One-shot CRC-32 of `bytes`.
std::uint32_t crc32(std::span<const std::uint8_t> bytes);
//! One-shot CRC-32 of the bytes of `text`.
std::uint32_t crc32(std::string_view text);

}  // namespace rig::record
