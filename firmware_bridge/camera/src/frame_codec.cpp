#include "firmware_bridge/camera/frame_codec.hpp"

#include <algorithm>
#include <cstring>

#include "firmware_bridge/bytes/little_endian.hpp"

namespace firmware_bridge::camera {

namespace {

constexpr std::size_t kCrcOffset = 60;

using bytes::load_le;
using bytes::store_le;

FrameHeader parse(const std::uint8_t* p) {
  FrameHeader h;
  h.camera_id = load_le<std::uint16_t>(p + 8);
  h.pixel_format = static_cast<PixelFormat>(load_le<std::uint16_t>(p + 10));
  h.sequence = load_le<std::uint32_t>(p + 12);
  h.width = load_le<std::uint32_t>(p + 16);
  h.height = load_le<std::uint32_t>(p + 20);
  h.stride = load_le<std::uint32_t>(p + 24);
  h.payload_size = load_le<std::uint32_t>(p + 28);
  h.timestamp_us = load_le<std::uint64_t>(p + 32);
  h.exposure_us = load_le<std::uint32_t>(p + 40);
  h.gain_milli = load_le<std::uint32_t>(p + 44);
  h.sender_dropped = load_le<std::uint32_t>(p + 48);
  h.flags = load_le<std::uint32_t>(p + 52);
  return h;
}

}  // namespace

int bytes_per_pixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::mono8:
      return 1;
    case PixelFormat::rgb8:
      return 3;
  }
  return 0;
}

std::array<std::uint8_t, kFrameHeaderSize> encode_header(const FrameHeader& h) {
  std::array<std::uint8_t, kFrameHeaderSize> out{};
  std::uint8_t* p = out.data();
  std::copy(kFrameMagic.begin(), kFrameMagic.end(), p);
  store_le<std::uint16_t>(p + 4, kFrameVersion);
  store_le<std::uint16_t>(p + 6, static_cast<std::uint16_t>(kFrameHeaderSize));
  store_le<std::uint16_t>(p + 8, h.camera_id);
  store_le<std::uint16_t>(p + 10, static_cast<std::uint16_t>(h.pixel_format));
  store_le<std::uint32_t>(p + 12, h.sequence);
  store_le<std::uint32_t>(p + 16, h.width);
  store_le<std::uint32_t>(p + 20, h.height);
  store_le<std::uint32_t>(p + 24, h.stride);
  store_le<std::uint32_t>(p + 28, h.payload_size);
  store_le<std::uint64_t>(p + 32, h.timestamp_us);
  store_le<std::uint32_t>(p + 40, h.exposure_us);
  store_le<std::uint32_t>(p + 44, h.gain_milli);
  store_le<std::uint32_t>(p + 48, h.sender_dropped);
  store_le<std::uint32_t>(p + 52, h.flags);
  store_le<std::uint32_t>(p + kCrcOffset, crc32({p, kCrcOffset}));
  return out;
}

std::vector<std::uint8_t> encode_frame(FrameHeader header, std::span<const std::uint8_t> payload) {
  header.payload_size = static_cast<std::uint32_t>(payload.size());
  const auto head = encode_header(header);
  std::vector<std::uint8_t> out(kFrameHeaderSize + payload.size());
  std::memcpy(out.data(), head.data(), kFrameHeaderSize);
  if (!payload.empty()) std::memcpy(out.data() + kFrameHeaderSize, payload.data(), payload.size());
  return out;
}

bool header_is_valid(const FrameHeader& h, std::size_t max_payload_bytes) {
  const int bpp = bytes_per_pixel(h.pixel_format);
  if (bpp == 0) return false;
  if (h.width == 0 || h.height == 0 || h.width > kMaxFrameSidePx || h.height > kMaxFrameSidePx)
    return false;
  const std::uint64_t row = std::uint64_t{h.width} * static_cast<std::uint64_t>(bpp);
  if (h.stride < row || h.stride > row + 4096) return false;  // padding of at most a page per row
  const std::uint64_t size = std::uint64_t{h.stride} * h.height;
  return size == h.payload_size && size <= max_payload_bytes;
}

FrameDecoder::FrameDecoder(std::size_t max_payload_bytes) : max_payload_(max_payload_bytes) {}

void FrameDecoder::feed(std::span<const std::uint8_t> bytes) {
  compact();
  buffer_.insert(buffer_.end(), bytes.begin(), bytes.end());
  stats_.bytes += bytes.size();
}

void FrameDecoder::compact() {
  if (begin_ == 0) return;
  if (begin_ >= buffer_.size()) {
    buffer_.clear();
  } else {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(begin_));
  }
  begin_ = 0;
}

void FrameDecoder::reset_stream() {
  buffer_.clear();
  begin_ = 0;
}

bool FrameDecoder::pop(Frame& out) {
  for (;;) {
    const std::uint8_t* data = buffer_.data() + begin_;
    const std::size_t available = buffer_.size() - begin_;
    // Hunt for the magic; keep a tail that may be its start.
    const auto* found = std::search(data, data + available, kFrameMagic.begin(), kFrameMagic.end());
    const std::size_t skip = static_cast<std::size_t>(found - data);
    if (skip == available) {
      const std::size_t keep = std::min<std::size_t>(available, kFrameMagic.size() - 1);
      stats_.skipped_bytes += available - keep;
      begin_ += available - keep;
      return false;
    }
    stats_.skipped_bytes += skip;
    begin_ += skip;
    if (buffer_.size() - begin_ < kFrameHeaderSize) return false;
    const std::uint8_t* head = buffer_.data() + begin_;
    const FrameHeader header = parse(head);
    const bool crc_ok = load_le<std::uint32_t>(head + kCrcOffset) == crc32({head, kCrcOffset});
    const bool version_ok = load_le<std::uint16_t>(head + 4) == kFrameVersion &&
                            load_le<std::uint16_t>(head + 6) == kFrameHeaderSize;
    if (!crc_ok || !version_ok || !header_is_valid(header, max_payload_)) {
      ++stats_.bad_headers;
      if (crc_ok && version_ok && header.payload_size > max_payload_) ++stats_.oversize;
      ++begin_;  // step past this magic and hunt again
      ++stats_.skipped_bytes;
      continue;
    }
    if (buffer_.size() - begin_ < kFrameHeaderSize + header.payload_size) return false;
    out.header = header;
    const std::uint8_t* payload = head + kFrameHeaderSize;
    out.payload.assign(payload, payload + header.payload_size);
    begin_ += kFrameHeaderSize + header.payload_size;
    ++stats_.frames;
    stats_.sender_dropped = header.sender_dropped;
    note_sequence(header);
    return true;
  }
}

void FrameDecoder::note_sequence(const FrameHeader& header) {
  if (have_sequence_) {
    if (header.sequence > last_sequence_ + 1) {
      ++stats_.sequence_gaps;
      stats_.frames_missed += header.sequence - last_sequence_ - 1;
    } else if (header.sequence <= last_sequence_) {
      ++stats_.sequence_restarts;
    }
  }
  have_sequence_ = true;
  last_sequence_ = header.sequence;
}

}  // namespace firmware_bridge::camera
