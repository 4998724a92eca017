#include "firmware_bridge/footswitch/footswitch_codec.hpp"

#include <algorithm>

namespace firmware_bridge::footswitch {

std::uint8_t crc8(std::span<const std::uint8_t> bytes) {
  std::uint8_t crc = 0;
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) {
      crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x07 : crc << 1);
    }
  }
  return crc;
}

std::array<std::uint8_t, kFrameSize> encode(const SwitchReport& r) {
  std::array<std::uint8_t, kFrameSize> f{
      kStartByte, kPayloadLength, r.sequence, r.switches, static_cast<std::uint8_t>(r.reason), 0};
  f[5] = crc8(std::span(f).subspan(1, 4));
  return f;
}

std::optional<SwitchReport> Decoder::push(std::uint8_t byte) {
  if (len_ == 0 && byte != kStartByte) {
    ++counters_.skipped_bytes;
    return std::nullopt;
  }
  buf_[len_++] = byte;
  if (len_ == 2 && buf_[1] != kPayloadLength) {
    ++counters_.bad_length;
    return resync();
  }
  if (len_ < kFrameSize) return std::nullopt;
  return check_frame();
}

std::optional<SwitchReport> Decoder::check_frame() {
  if (crc8(std::span(buf_).subspan(1, 4)) != buf_[5]) {
    ++counters_.bad_checksum;
    return resync();
  }
  len_ = 0;
  if (buf_[4] > static_cast<std::uint8_t>(Reason::kChange)) {
    ++counters_.bad_reason;
    return std::nullopt;
  }
  SwitchReport r{buf_[2], buf_[3], static_cast<Reason>(buf_[4])};
  if (last_sequence_) {
    counters_.lost_frames += static_cast<std::uint8_t>(r.sequence - *last_sequence_ - 1);
  }
  last_sequence_ = r.sequence;
  ++counters_.frames;
  return r;
}

std::optional<SwitchReport> Decoder::resync() {
  // Replay the bytes after the rejected start byte; at most kFrameSize - 1 of them,
  // so the work per input byte stays bounded.
  std::array<std::uint8_t, kFrameSize> pending{};
  const std::size_t n = len_ - 1;
  std::copy_n(buf_.begin() + 1, n, pending.begin());
  len_ = 0;
  std::optional<SwitchReport> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (auto r = push(pending[i])) out = r;
  }
  return out;
}

}  // namespace firmware_bridge::footswitch
