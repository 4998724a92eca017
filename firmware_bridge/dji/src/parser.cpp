#include "firmware_bridge/dji/parser.hpp"

#include <algorithm>
#include <cstring>

#include "firmware_bridge/bytes/little_endian.hpp"
#include "firmware_bridge/dji/aes.hpp"
#include "firmware_bridge/dji/crc.hpp"

namespace firmware_bridge::dji {

std::string_view to_string(Rejection reason) {
  switch (reason) {
    case Rejection::garbage_byte:
      return "garbage_byte";
    case Rejection::bad_header_crc:
      return "bad_header_crc";
    case Rejection::bad_version:
      return "bad_version";
    case Rejection::bad_reserved:
      return "bad_reserved";
    case Rejection::bad_length:
      return "bad_length";
    case Rejection::oversize_length:
      return "oversize_length";
    case Rejection::bad_encryption:
      return "bad_encryption";
    case Rejection::bad_padding:
      return "bad_padding";
    case Rejection::bad_body_crc:
      return "bad_body_crc";
    case Rejection::no_key:
      return "no_key";
    case Rejection::count_:
      break;
  }
  return "unknown";
}

std::uint64_t ParserCounters::rejected_frames() const {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < rejected.size(); ++i) n += rejected[i];
  return n;
}

FrameParser::FrameParser(std::size_t max_frame_size)
    : max_frame_size_(std::clamp<std::size_t>(max_frame_size, kHeaderSize, kMaxFrameSize)) {}

void FrameParser::reset() {
  discard_buffer();
  counters_ = {};
}

void FrameParser::discard_buffer() {
  len_ = 0;
  want_ = kHeaderSize;
  consumed_ = 0;
  checked_len_ = 0;
}

// Drops `count` bytes from the front, then everything up to the next SOF
// (counted as garbage), so buf_[0] is always a SOF when len_ > 0.
void FrameParser::drop_front(std::size_t count) {
  count = std::min(count, len_);
  std::uint8_t* next = std::find(buf_.data() + count, buf_.data() + len_, kSof);
  const auto skip = static_cast<std::size_t>(next - buf_.data());
  counters_.rejected[static_cast<std::size_t>(Rejection::garbage_byte)] +=
      static_cast<std::uint64_t>(
          std::count_if(buf_.data() + count, next, [](std::uint8_t b) { return b != kSof; }));
  len_ -= skip;
  if (len_ > 0) std::memmove(buf_.data(), buf_.data() + skip, len_);
  want_ = kHeaderSize;
  checked_len_ = 0;
}

void FrameParser::reject(Rejection reason, std::size_t drop) {
  ++counters_.rejected[static_cast<std::size_t>(reason)];
  drop_front(drop);
}

std::size_t FrameParser::append(std::span<const std::uint8_t> bytes) {
  std::size_t used = 0;
  if (len_ == 0) {  // hunt for a SOF
    const auto sof = std::find(bytes.begin(), bytes.end(), kSof);
    used = static_cast<std::size_t>(sof - bytes.begin());
    counters_.rejected[static_cast<std::size_t>(Rejection::garbage_byte)] += used;
    if (sof == bytes.end()) return used;
  }
  const std::size_t n = std::min(bytes.size() - used, want_ - len_);
  std::memcpy(buf_.data() + len_, bytes.data() + used, n);
  len_ += n;
  return used + n;
}

// Header checks, strongest first: a wrong CRC16 means "not a frame here";
// the later checks only speak about headers that are intact.
bool FrameParser::check_header(std::size_t& frame_len) {
  const std::uint8_t* h = buf_.data();
  if (crc16({h, kHeaderSize}) != 0) return reject(Rejection::bad_header_crc, 1), false;
  const unsigned len_ver = bytes::load_le<std::uint16_t>(h + 1);
  if ((len_ver >> 10) != 0) return reject(Rejection::bad_version, 1), false;
  if ((h[3] & 0xC0U) != 0 || h[5] != 0 || h[6] != 0 || h[7] != 0) {
    return reject(Rejection::bad_reserved, 1), false;
  }
  frame_len = len_ver & 0x3FFU;
  if (frame_len < kHeaderSize ||
      (frame_len > kHeaderSize && frame_len < kHeaderSize + kCrc32Size)) {
    return reject(Rejection::bad_length, 1), false;
  }
  if (frame_len > max_frame_size_) return reject(Rejection::oversize_length, 1), false;
  const unsigned enc = h[4] >> 5;
  const unsigned pad = h[4] & 0x1FU;
  const std::size_t body = frame_len == kHeaderSize ? 0 : frame_len - kHeaderSize - kCrc32Size;
  if (enc > 1 || (enc == 1 && (body == 0 || body % kAesBlock != 0))) {
    return reject(Rejection::bad_encryption, 1), false;
  }
  if ((enc == 0 && pad != 0) || (enc == 1 && (pad < 1 || pad > kAesBlock || pad > body))) {
    return reject(Rejection::bad_padding, 1), false;
  }
  return true;
}

bool FrameParser::evaluate(FrameView& view) {
  if (consumed_ > 0) {
    drop_front(consumed_);
    consumed_ = 0;
  }
  for (;;) {
    if (len_ < kHeaderSize) {
      want_ = kHeaderSize;
      return false;
    }
    // The header is checked once per candidate, not again for every byte fed.
    std::size_t frame_len = checked_len_;
    if (frame_len == 0) {
      if (!check_header(frame_len)) continue;
      checked_len_ = frame_len;
    }
    want_ = frame_len;
    if (len_ < frame_len) return false;
    if (frame_len > kHeaderSize && crc32({buf_.data(), frame_len}) != 0) {
      reject(Rejection::bad_body_crc, 1);
      continue;
    }
    const std::uint8_t* h = buf_.data();
    const bool aes = (h[4] >> 5) == 1;
    std::size_t body = frame_len == kHeaderSize ? 0 : frame_len - kHeaderSize - kCrc32Size;
    std::span<const std::uint8_t> data{h + kHeaderSize, body};
    if (aes) {
      // Intact frame, so skip all of it if we cannot read it.
      if (cipher_ == nullptr ||
          !cipher_->decrypt(data, std::span<std::uint8_t>{plain_.data(), body})) {
        reject(Rejection::no_key, frame_len);
        continue;
      }
      body -= h[4] & 0x1FU;
      data = {plain_.data(), body};
    }
    view.header.session = h[3] & 0x1FU;
    view.header.is_ack = (h[3] & 0x20U) != 0;
    view.header.encryption = aes ? Encryption::aes : Encryption::none;
    view.header.seq = bytes::load_le<std::uint16_t>(h + 8);
    view.data = data;
    view.wire = {h, frame_len};
    ++counters_.frames;
    consumed_ = frame_len;
    return true;
  }
}

}  // namespace firmware_bridge::dji
