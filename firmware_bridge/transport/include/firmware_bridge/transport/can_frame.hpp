#pragma once
// A classic CAN 2.0 frame and its 16-byte wire form, which is exactly the
// memory layout of Linux's `struct can_frame` (little-endian):
//
// | bytes | content                                                        |
// |-------|----------------------------------------------------------------|
// | 0–3   | uint32 can_id: bits 0–28 id, bit 29 error, bit 30 RTR, bit 31 EFF |
// | 4     | uint8 DLC (0–8)                                                |
// | 5–7   | padding, zero                                                  |
// | 8–15  | data (bytes beyond DLC are zero)                               |
//
// The UDP backend carries one such frame per datagram, so a capture of
// either backend decodes with the same code.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace firmware_bridge::transport {

struct CanFrame {
  std::uint32_t id = 0;   //!< 11-bit standard or 29-bit extended identifier
  bool extended = false;  //!< 29-bit identifier (EFF)
  bool remote = false;    //!< remote transmission request (RTR)
  std::uint8_t dlc = 0;   //!< data length 0–8
  std::array<std::uint8_t, 8> data{};

  bool operator==(const CanFrame&) const = default;
};

inline constexpr std::size_t kCanWireSize = 16;

enum class CanDecodeError {
  wrong_size,       //!< not 16 bytes
  error_frame,      //!< the error flag is set (bus error reports are not data)
  bad_dlc,          //!< DLC above 8
  bad_standard_id,  //!< a standard frame with an id above 0x7FF
  nonzero_padding,  //!< padding or bytes past DLC not zero
};

std::string_view to_string(CanDecodeError error);

//! Whether `frame` can be sent: DLC ≤ 8, id within 11 or 29 bits.
bool is_valid(const CanFrame& frame);

//! The wire form; `frame` must be valid.
std::array<std::uint8_t, kCanWireSize> encode_can_frame(const CanFrame& frame);

//! Decodes a wire form; nullopt with `error` set when malformed.
std::optional<CanFrame> decode_can_frame(std::span<const std::uint8_t> bytes,
                                         CanDecodeError* error = nullptr);

}  // namespace firmware_bridge::transport
