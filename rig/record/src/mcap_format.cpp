#include "rig/record/mcap_format.hpp"

namespace rig::record::mcap {

void ByteWriter::str(std::string_view s) {
  u32(static_cast<std::uint32_t>(s.size()));
  bytes(s);
}

std::size_t ByteWriter::begin_record(Op op) {
  u8(static_cast<std::uint8_t>(op));
  const std::size_t pos = out_.size();
  u64(0);
  return pos;
}

void ByteWriter::end_record(std::size_t length_pos) {
  firmware_bridge::bytes::store_le<std::uint64_t>(out_.data() + length_pos,
                                                  out_.size() - length_pos - 8);
}

std::size_t ByteWriter::begin_u32_length() {
  const std::size_t pos = out_.size();
  u32(0);
  return pos;
}

void ByteWriter::end_u32_length(std::size_t pos) {
  firmware_bridge::bytes::store_le(out_.data() + pos,
                                   static_cast<std::uint32_t>(out_.size() - pos - 4));
}

std::span<const std::uint8_t> ByteReader::bytes(std::uint64_t n) {
  if (!ok_ || remaining() < n) {
    ok_ = false;
    return {};
  }
  auto out = in_.subspan(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return out;
}

std::string ByteReader::str() {
  const std::uint32_t n = u32();
  auto b = bytes(n);
  return std::string(b.begin(), b.end());
}

}  // namespace rig::record::mcap
