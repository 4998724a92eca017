#include "firmware_bridge/camera/frame_codec.hpp"

#include <algorithm>
#include <cstring>

namespace firmware_bridge::camera {

namespace {

constexpr std::size_t kCrcOffset = 60;

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void put64(std::uint8_t* p, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint16_t get16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get32(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
         (std::uint32_t{p[3]} << 24);
}
std::uint64_t get64(const std::uint8_t* p) {
  return std::uint64_t{get32(p)} | (std::uint64_t{get32(p + 4)} << 32);
}

FrameHeader parse(const std::uint8_t* p) {
  FrameHeader h;
  h.camera_id = get16(p + 8);
  h.pixel_format = static_cast<PixelFormat>(get16(p + 10));
  h.sequence = get32(p + 12);
  h.width = get32(p + 16);
  h.height = get32(p + 20);
  h.stride = get32(p + 24);
  h.payload_size = get32(p + 28);
  h.timestamp_us = get64(p + 32);
  h.exposure_us = get32(p + 40);
  h.gain_milli = get32(p + 44);
  h.sender_dropped = get32(p + 48);
  h.flags = get32(p + 52);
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

std::uint32_t crc32(std::span<const std::uint8_t> bytes) {
  static const auto table = make_crc_table();
  std::uint32_t c = 0xFFFFFFFFu;
  for (const std::uint8_t b : bytes) c = table[(c ^ b) & 0xff] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::array<std::uint8_t, kFrameHeaderSize> encode_header(const FrameHeader& h) {
  std::array<std::uint8_t, kFrameHeaderSize> out{};
  std::uint8_t* p = out.data();
  std::copy(kFrameMagic.begin(), kFrameMagic.end(), p);
  put16(p + 4, kFrameVersion);
  put16(p + 6, static_cast<std::uint16_t>(kFrameHeaderSize));
  put16(p + 8, h.camera_id);
  put16(p + 10, static_cast<std::uint16_t>(h.pixel_format));
  put32(p + 12, h.sequence);
  put32(p + 16, h.width);
  put32(p + 20, h.height);
  put32(p + 24, h.stride);
  put32(p + 28, h.payload_size);
  put64(p + 32, h.timestamp_us);
  put32(p + 40, h.exposure_us);
  put32(p + 44, h.gain_milli);
  put32(p + 48, h.sender_dropped);
  put32(p + 52, h.flags);
  put32(p + kCrcOffset, crc32({p, kCrcOffset}));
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
    const bool crc_ok = get32(head + kCrcOffset) == crc32({head, kCrcOffset});
    const bool version_ok = get16(head + 4) == kFrameVersion && get16(head + 6) == kFrameHeaderSize;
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
