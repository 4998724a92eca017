#include "firmware_bridge/dji/frame.hpp"

#include <algorithm>
#include <cstring>

#include "firmware_bridge/bytes/little_endian.hpp"
#include "firmware_bridge/dji/aes.hpp"
#include "firmware_bridge/dji/crc.hpp"

namespace firmware_bridge::dji {
namespace {

std::size_t padding_for(std::size_t data_size, Encryption encryption) {
  return encryption == Encryption::aes ? kAesBlock - (data_size % kAesBlock) : 0;
}

// Writes `parts` one after another as the data of the frame; the parts let a
// command's set/id precede its payload without an intermediate copy.
std::size_t encode_parts(const FrameHeader& h, std::span<const std::uint8_t> prefix,
                         std::span<const std::uint8_t> body, std::span<std::uint8_t> out,
                         const AesEcb* cipher) {
  const std::size_t w = prefix.size() + body.size();
  if (h.session > kMaxSession) return 0;
  if (h.encryption == Encryption::aes && (cipher == nullptr || w == 0)) return 0;
  if (w > kMaxDataSize) return 0;
  const std::size_t pad = padding_for(w, h.encryption);
  const std::size_t len = frame_size(w, h.encryption);
  if (len > kMaxFrameSize || out.size() < len) return 0;

  std::uint8_t* p = out.data();
  p[0] = kSof;
  bytes::store_le(p + 1, static_cast<std::uint16_t>(len));  // VER = 0 in bits 10-15
  p[3] = static_cast<std::uint8_t>((h.session & 0x1FU) | (h.is_ack ? 0x20U : 0U));
  p[4] = static_cast<std::uint8_t>((pad & 0x1FU) | (static_cast<unsigned>(h.encryption) << 5));
  p[5] = p[6] = p[7] = 0;
  bytes::store_le(p + 8, h.seq);
  bytes::store_le(p + 10, crc16({p, 10}));
  if (len == kHeaderSize) return len;

  std::uint8_t* d = p + kHeaderSize;
  if (!prefix.empty()) std::memcpy(d, prefix.data(), prefix.size());
  if (!body.empty()) std::memcpy(d + prefix.size(), body.data(), body.size());
  std::fill(d + w, d + w + pad, std::uint8_t{0});
  if (h.encryption == Encryption::aes) {
    std::span<std::uint8_t> block{d, w + pad};
    if (!cipher->encrypt(block, block)) return 0;
  }
  bytes::store_le(p + len - kCrc32Size, crc32({p, len - kCrc32Size}));
  return len;
}

}  // namespace

std::size_t frame_size(std::size_t data_size, Encryption encryption) {
  if (data_size == 0 && encryption == Encryption::none) return kHeaderSize;
  return kHeaderSize + data_size + padding_for(data_size, encryption) + kCrc32Size;
}

std::size_t encode_frame(const FrameHeader& header, std::span<const std::uint8_t> data,
                         std::span<std::uint8_t> out, const AesEcb* cipher) {
  return encode_parts(header, {}, data, out, cipher);
}

std::size_t encode_command(const FrameHeader& header, std::uint8_t cmd_set, std::uint8_t cmd_id,
                           std::span<const std::uint8_t> payload, std::span<std::uint8_t> out,
                           const AesEcb* cipher) {
  const std::array<std::uint8_t, 2> key{cmd_set, cmd_id};
  return encode_parts(header, key, payload, out, cipher);
}

FrameBytes make_frame(const FrameHeader& header, std::span<const std::uint8_t> data,
                      const AesEcb* cipher) {
  FrameBytes f;
  f.size = encode_frame(header, data, f.bytes, cipher);
  return f;
}

FrameBytes make_command(const FrameHeader& header, std::uint8_t cmd_set, std::uint8_t cmd_id,
                        std::span<const std::uint8_t> payload, const AesEcb* cipher) {
  FrameBytes f;
  f.size = encode_command(header, cmd_set, cmd_id, payload, f.bytes, cipher);
  return f;
}

}  // namespace firmware_bridge::dji
