#include "firmware_bridge/transport/can_frame.hpp"

#include "firmware_bridge/bytes/little_endian.hpp"

namespace firmware_bridge::transport {
namespace {
constexpr std::uint32_t kExtendedFlag = 0x80000000u;  // CAN_EFF_FLAG
constexpr std::uint32_t kRemoteFlag = 0x40000000u;    // CAN_RTR_FLAG
constexpr std::uint32_t kErrorFlag = 0x20000000u;     // CAN_ERR_FLAG
constexpr std::uint32_t kExtendedMask = 0x1FFFFFFFu;
constexpr std::uint32_t kStandardMask = 0x7FFu;

std::optional<CanFrame> fail(CanDecodeError* error, CanDecodeError why) {
  if (error) *error = why;
  return std::nullopt;
}
}  // namespace

std::string_view to_string(CanDecodeError error) {
  switch (error) {
    case CanDecodeError::wrong_size:
      return "wrong_size";
    case CanDecodeError::error_frame:
      return "error_frame";
    case CanDecodeError::bad_dlc:
      return "bad_dlc";
    case CanDecodeError::bad_standard_id:
      return "bad_standard_id";
    case CanDecodeError::nonzero_padding:
      return "nonzero_padding";
  }
  return "?";
}

bool is_valid(const CanFrame& frame) {
  return frame.dlc <= 8 && frame.id <= (frame.extended ? kExtendedMask : kStandardMask);
}

std::array<std::uint8_t, kCanWireSize> encode_can_frame(const CanFrame& frame) {
  std::uint32_t can_id = frame.id & (frame.extended ? kExtendedMask : kStandardMask);
  if (frame.extended) can_id |= kExtendedFlag;
  if (frame.remote) can_id |= kRemoteFlag;
  std::array<std::uint8_t, kCanWireSize> out{};
  bytes::store_le(out.data(), can_id);
  out[4] = frame.dlc;
  for (std::size_t i = 0; i < frame.dlc && i < 8; ++i) out[8 + i] = frame.data[i];
  return out;
}

std::optional<CanFrame> decode_can_frame(std::span<const std::uint8_t> bytes,
                                         CanDecodeError* error) {
  if (bytes.size() != kCanWireSize) return fail(error, CanDecodeError::wrong_size);
  const std::uint32_t can_id = firmware_bridge::bytes::load_le<std::uint32_t>(bytes.data());
  if (can_id & kErrorFlag) return fail(error, CanDecodeError::error_frame);
  CanFrame frame;
  frame.extended = (can_id & kExtendedFlag) != 0;
  frame.remote = (can_id & kRemoteFlag) != 0;
  frame.id = can_id & kExtendedMask;
  frame.dlc = bytes[4];
  if (frame.dlc > 8) return fail(error, CanDecodeError::bad_dlc);
  if (!frame.extended && frame.id > kStandardMask)
    return fail(error, CanDecodeError::bad_standard_id);
  if (bytes[5] || bytes[6] || bytes[7]) return fail(error, CanDecodeError::nonzero_padding);
  for (std::size_t i = 0; i < 8; ++i) {
    if (i < frame.dlc) {
      frame.data[i] = bytes[8 + i];
    } else if (bytes[8 + i] != 0) {
      return fail(error, CanDecodeError::nonzero_padding);
    }
  }
  return frame;
}

}  // namespace firmware_bridge::transport
