#pragma once
// DJI OPEN frame (Matrice 100, Onboard-SDK 3.x). Little-endian, packed.
//
//   byte  | content
//   ------+-----------------------------------------------------------------
//   0     | SOF 0xAA
//   1-2   | uint16: bits 0-9 LEN (whole frame incl. CRC32), bits 10-15 VER = 0
//   3     | bits 0-4 SESSION, bit 5 ACK flag, bits 6-7 reserved = 0
//   4     | bits 0-4 PADDING, bits 5-7 ENC (0 none, 1 AES-256-ECB)
//   5-7   | reserved = 0
//   8-9   | SEQ uint16
//   10-11 | CRC16 over bytes 0-9
//   12... | data (+ PADDING bytes when encrypted). Command: cmd_set, cmd_id,
//         | payload. ACK: the ACK payload only.
//   last4 | CRC32 over every byte before it (absent when LEN = 12)
//
// Encrypted: w = data length, PADDING = 16 - (w mod 16) in 1..16,
// LEN = 12 + w + PADDING + 4; data+padding encrypted, CRCs over ciphertext.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace firmware_bridge::dji {

class AesEcb;

inline constexpr std::uint8_t kSof = 0xAA;
//! Header bytes, CRC16 included.
inline constexpr std::size_t kHeaderSize = 12;
inline constexpr std::size_t kCrc32Size = 4;
//! Largest LEN the 10-bit field can carry, and the default parser limit.
inline constexpr std::size_t kMaxFrameSize = 1023;
//! Largest data (set/id/payload + padding) of a frame: 1023 - 16.
inline constexpr std::size_t kMaxDataSize = kMaxFrameSize - kHeaderSize - kCrc32Size;
//! Longest ACK frame the SDK accepts.
inline constexpr std::size_t kMaxAckFrameSize = 107;
//! Highest session number.
inline constexpr std::uint8_t kMaxSession = 31;

enum class Encryption : std::uint8_t { none = 0, aes = 1 };

//! The header fields a sender chooses; LEN and PADDING follow from the data.
struct FrameHeader {
  std::uint8_t session = 0;                  //!< 0 no ACK, 1 ACK optional, 2-31 ACK required
  bool is_ack = false;                       //!< true for an ACK frame
  Encryption encryption = Encryption::none;  //!< AES when the data is encrypted
  std::uint16_t seq = 0;                     //!< sequence number, echoed by the ACK
  bool operator==(const FrameHeader&) const = default;
};

//! A fixed-capacity encoded frame (no heap).
struct FrameBytes {
  std::array<std::uint8_t, kMaxFrameSize> bytes;  //!< storage; only [0, size) is defined
  std::size_t size = 0;                             //!< bytes used
  //! The encoded frame.
  std::span<const std::uint8_t> view() const { return {bytes.data(), size}; }
};

//! Frame length for `data_size` bytes of data (0 gives the 12-byte header-only frame).
std::size_t frame_size(std::size_t data_size, Encryption encryption);

//! Encodes `data` (set/id/payload for a command, the payload for an ACK) into
//! `out`. `cipher` is required for Encryption::aes. Returns the frame length, or
//! 0 when the data is too long, `out` too small, the session out of range, or
//! encryption is asked without a cipher.
std::size_t encode_frame(const FrameHeader& header, std::span<const std::uint8_t> data,
                         std::span<std::uint8_t> out, const AesEcb* cipher = nullptr);

//! Same as encode_frame with data = {cmd_set, cmd_id, payload...}.
std::size_t encode_command(const FrameHeader& header, std::uint8_t cmd_set, std::uint8_t cmd_id,
                           std::span<const std::uint8_t> payload, std::span<std::uint8_t> out,
                           const AesEcb* cipher = nullptr);

//! encode_frame into a FrameBytes (size 0 on failure).
FrameBytes make_frame(const FrameHeader& header, std::span<const std::uint8_t> data,
                      const AesEcb* cipher = nullptr);
//! encode_command into a FrameBytes (size 0 on failure).
FrameBytes make_command(const FrameHeader& header, std::uint8_t cmd_set, std::uint8_t cmd_id,
                        std::span<const std::uint8_t> payload, const AesEcb* cipher = nullptr);

}  // namespace firmware_bridge::dji
