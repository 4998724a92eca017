#pragma once
// The two checksums of the DJI OPEN frame. Both use reflected tables and the
// update crc = (crc >> 8) ^ T[(crc ^ byte) & 0xFF], seeded with 0x3AA3 and
// without a final XOR, so running either over an intact frame (header for
// CRC16, whole frame for CRC32) yields 0.
//
//   CRC16: table of reflected 0x8005 (0xA001), init 0x3AA3; "123456789" -> 0x2752
//   CRC32: table of reflected 0x04C11DB7 (0xEDB88320), init 0x00003AA3;
//          "123456789" -> 0xE4D9DC14 (not the standard CRC-32)

#include <cstdint>
#include <span>

namespace firmware_bridge::dji {

//! Seed of both CRCs.
inline constexpr std::uint16_t kCrc16Init = 0x3AA3;
inline constexpr std::uint32_t kCrc32Init = 0x00003AA3;

//! CRC16 of `bytes`, continuing from `crc`.
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = kCrc16Init);
//! CRC32 of `bytes`, continuing from `crc`.
std::uint32_t crc32(std::span<const std::uint8_t> bytes, std::uint32_t crc = kCrc32Init);

}  // namespace firmware_bridge::dji
