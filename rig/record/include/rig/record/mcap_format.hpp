#pragma once
// The parts of the MCAP container format (https://mcap.dev/spec, major
// version 0) that rig_record writes and reads. All integers little-endian.
//
// File:   <magic 8> <Header> <data section ... DataEnd> <summary> <summary offsets> <Footer> <magic
// 8> Magic:  89 4D 43 41 50 30 0D 0A   ("\x89MCAP0\r\n") Record: <opcode u8> <content length u64>
// <content> String: <u32 byte length><utf-8>;  Map/Array: <u32 byte length><entries>
//
// | op   | record        | content fields (in order)                                           |
// |------|---------------|---------------------------------------------------------------------|
// | 0x01 | Header        | profile str, library str                                            |
// | 0x02 | Footer        | summary_start u64, summary_offset_start u64, summary_crc u32        |
// | 0x03 | Schema        | id u16, name str, encoding str, data (u32 len + bytes)              |
// | 0x04 | Channel       | id u16, schema_id u16, topic str, message_encoding str,             |
// |      |               | metadata Map<str,str>                                               |
// | 0x05 | Message       | channel_id u16, sequence u32, log_time u64, publish_time u64,       |
// |      |               | data (rest of record, no length prefix)                             |
// | 0x06 | Chunk         | message_start_time u64, message_end_time u64, uncompressed_size u64,|
// |      |               | uncompressed_crc u32, compression str, records (u64 len + bytes)    |
// | 0x07 | MessageIndex  | channel_id u16, Array<(log_time u64, offset u64)>; offset relative  |
// |      |               | to the start of the chunk's uncompressed records                    |
// | 0x08 | ChunkIndex    | message_start_time u64, message_end_time u64, chunk_start_offset u64|
// |      |               | chunk_length u64, message_index_offsets Map<u16,u64>,               |
// |      |               | message_index_length u64, compression str, compressed_size u64,     |
// |      |               | uncompressed_size u64                                               |
// | 0x0B | Statistics    | message_count u64, schema_count u16, channel_count u32,             |
// |      |               | attachment_count u32, metadata_count u32, chunk_count u32,          |
// |      |               | message_start_time u64, message_end_time u64,                       |
// |      |               | channel_message_counts Map<u16,u64>                                 |
// | 0x0E | SummaryOffset | group_opcode u8, group_start u64, group_length u64                  |
// | 0x0F | DataEnd       | data_section_crc u32                                                |
//
// CRCs (CRC-32/ISO-HDLC, firmware_bridge/bytes/crc32.hpp): Chunk.uncompressed_crc over the records
// field; DataEnd.data_section_crc over every byte from the leading magic up to the DataEnd record;
// Footer.summary_crc over every byte from summary_start up to and including
// Footer.summary_offset_start (opcode and length included).

#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_bridge/bytes/little_endian.hpp"

namespace rig::record::mcap {

//! The 8 magic bytes at both ends of a file.
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

//! Record opcodes (subset of the spec; others are skipped by the reader).
enum class Op : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

//! Bytes of opcode + content length in front of every record.
inline constexpr std::size_t kRecordPrefixSize = 9;
//! Size of a whole Footer record (prefix + 8 + 8 + 4).
inline constexpr std::size_t kFooterRecordSize = kRecordPrefixSize + 20;

//! Appends little-endian fields to a byte buffer.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { little_endian(v); }
  void u32(std::uint32_t v) { little_endian(v); }
  void u64(std::uint64_t v) { little_endian(v); }
  //! Raw bytes with no prefix.
  void bytes(std::string_view b) { append(b.data(), b.size()); }
  void bytes(std::span<const std::uint8_t> b) { append(b.data(), b.size()); }
  //! A String: u32 length then bytes.
  void str(std::string_view s);
  //! Starts a record; returns the position of its length field for end_record().
  std::size_t begin_record(Op op);
  //! Patches the content length of the record begun at `length_pos`.
  void end_record(std::size_t length_pos);
  //! Reserves a u32 byte-length prefix (Map/Array); returns its position.
  std::size_t begin_u32_length();
  //! Patches the u32 prefix at `pos` with the number of bytes written since.
  void end_u32_length(std::size_t pos);
  std::size_t size() const { return out_.size(); }

 private:
  // resize + memcpy rather than insert(): GCC 12 warns falsely (-Wstringop-overflow) on the latter.
  void append(const void* data, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = out_.size();
    out_.resize(at + n);
    std::memcpy(out_.data() + at, data, n);
  }
  template <typename T>
  void little_endian(T v) {
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    firmware_bridge::bytes::store_le(out_.data() + at, v);
  }
  std::vector<std::uint8_t>& out_;
};

//! Reads little-endian fields from a byte span; every read is bounds-checked
//! and a short read sets ok() to false (and returns zeros) instead of throwing.
class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint8_t u8() { return little_endian<std::uint8_t>(); }
  std::uint16_t u16() { return little_endian<std::uint16_t>(); }
  std::uint32_t u32() { return little_endian<std::uint32_t>(); }
  std::uint64_t u64() { return little_endian<std::uint64_t>(); }
  //! A String (u32 length + bytes).
  std::string str();
  //! `n` raw bytes.
  std::span<const std::uint8_t> bytes(std::uint64_t n);
  //! Everything not read yet.
  std::span<const std::uint8_t> rest() { return bytes(remaining()); }
  std::size_t remaining() const { return in_.size() - pos_; }
  std::size_t position() const { return pos_; }
  bool ok() const { return ok_; }

 private:
  template <typename T>
  T little_endian() {
    if (!ok_ || remaining() < sizeof(T)) {
      ok_ = false;
      return 0;
    }
    const T v = firmware_bridge::bytes::load_le<T>(in_.data() + pos_);
    pos_ += sizeof(T);
    return v;
  }
  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace rig::record::mcap
