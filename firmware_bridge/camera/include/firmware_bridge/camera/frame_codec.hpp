#pragma once
// Frame stream codec: one header followed by the image bytes, repeated on a
// byte stream (TCP or a Unix stream socket). docs/protocols/frame-stream.md.
//
// Header, 64 bytes, little-endian:
//
//   off size field           notes
//    0   4   magic            "HRFS" (0x48 0x52 0x46 0x53)
//    4   2   version          1
//    6   2   header_size      64
//    8   2   camera_id        from models/cameras/*.yaml
//   10   2   pixel_format     1 mono8, 2 rgb8
//   12   4   sequence         per camera, +1 per exposure; gaps are lost frames
//   16   4   width            [px], 1..8192
//   20   4   height           [px], 1..8192
//   24   4   stride           bytes per row, >= width * bytes per pixel
//   28   4   payload_size     = stride * height, <= the receiver's limit
//   32   8   timestamp_us     mid-exposure, in the flight controller's clock [us]
//   40   4   exposure_us      exposure time [us]
//   44   4   gain_milli       analog gain * 1000
//   48   4   sender_dropped   frames the sender dropped for this connection so far
//   52   4   flags            0 (reserved)
//   56   4   reserved         0
//   60   4   header_crc       CRC-32 (IEEE 802.3, as zlib) of bytes 0..59
//   64   payload_size bytes of pixels, rows top to bottom
//
// The decoder is fed bytes as they arrive and keeps explicit state; it does no
// I/O. A bad magic, a bad CRC, an unknown version or absurd sizes are counted
// and the decoder resynchronises on the next magic, so garbage costs frames,
// never memory or a crash.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "firmware_bridge/bytes/crc32.hpp"

namespace firmware_bridge::camera {

inline constexpr std::array<std::uint8_t, 4> kFrameMagic{'H', 'R', 'F', 'S'};
inline constexpr std::uint16_t kFrameVersion = 1;
inline constexpr std::size_t kFrameHeaderSize = 64;
inline constexpr std::uint32_t kMaxFrameSidePx = 8192;

enum class PixelFormat : std::uint16_t { mono8 = 1, rgb8 = 2 };

//! Bytes per pixel of a format; 0 for an unknown one.
int bytes_per_pixel(PixelFormat format);

struct FrameHeader {
  std::uint16_t camera_id = 0;
  PixelFormat pixel_format = PixelFormat::mono8;
  std::uint32_t sequence = 0;
  std::uint32_t width = 0;           //!< [px]
  std::uint32_t height = 0;          //!< [px]
  std::uint32_t stride = 0;          //!< [bytes per row]
  std::uint32_t payload_size = 0;    //!< [bytes]
  std::uint64_t timestamp_us = 0;    //!< flight controller clock [us]
  std::uint32_t exposure_us = 0;     //!< [us]
  std::uint32_t gain_milli = 1000;   //!< analog gain * 1000
  std::uint32_t sender_dropped = 0;  //!< frames the sender dropped on this connection
  std::uint32_t flags = 0;
  bool operator==(const FrameHeader&) const = default;
};

struct Frame {
  FrameHeader header;
  std::vector<std::uint8_t> payload;
};

//! The header's CRC: CRC-32/ISO-HDLC (firmware_bridge/bytes/crc32.hpp).
using firmware_bridge::bytes::crc32;

//! Writes the 64-byte header; payload_size must already equal stride * height.
std::array<std::uint8_t, kFrameHeaderSize> encode_header(const FrameHeader& header);
//! Header plus payload in one buffer (tests, small frames); sets payload_size from the payload.
std::vector<std::uint8_t> encode_frame(FrameHeader header, std::span<const std::uint8_t> payload);

struct DecoderStats {
  std::uint64_t frames = 0;         //!< complete frames decoded
  std::uint64_t bytes = 0;          //!< bytes fed
  std::uint64_t skipped_bytes = 0;  //!< bytes discarded while hunting for a magic
  std::uint64_t bad_headers = 0;    //!< magic found but CRC, version or sizes wrong
  std::uint64_t oversize = 0;  //!< headers whose payload exceeds the limit (subset of bad_headers)
  std::uint64_t sequence_gaps = 0;      //!< times the sequence jumped forward by more than one
  std::uint64_t frames_missed = 0;      //!< frames missing in those gaps
  std::uint64_t sequence_restarts = 0;  //!< sequence went backwards (the camera restarted)
  std::uint32_t sender_dropped = 0;     //!< the sender's own drop count, from the last header
};

//! Validates a decoded header against the protocol's limits; returns false for absurd ones.
bool header_is_valid(const FrameHeader& header, std::size_t max_payload_bytes);

class FrameDecoder {
 public:
  //! `max_payload_bytes` bounds the memory one frame may claim.
  explicit FrameDecoder(std::size_t max_payload_bytes = std::size_t{64} << 20);

  //! Appends received bytes; call pop() until it returns false.
  void feed(std::span<const std::uint8_t> bytes);
  //! Moves the next complete frame into `out`; false when none is complete.
  bool pop(Frame& out);
  //! Forgets partial data (after a reconnect); keeps statistics and the sequence history.
  void reset_stream();

  const DecoderStats& stats() const { return stats_; }

 private:
  void note_sequence(const FrameHeader& header);
  void compact();

  std::size_t max_payload_;
  std::vector<std::uint8_t> buffer_;
  std::size_t begin_ = 0;  // first unconsumed byte of buffer_
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
  DecoderStats stats_;
};

}  // namespace firmware_bridge::camera
