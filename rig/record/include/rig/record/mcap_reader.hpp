#pragma once
// Reads MCAP files written by Recorder (and other uncompressed MCAP files) in
// the two ways readers do:
//
// - read_mcap_stream(): from the leading magic, record by record, into chunks,
//   until the Footer or the end of the bytes. Works on a file whose writer was
//   killed (no summary, no footer, perhaps a cut-off last record): everything
//   up to the last complete record is returned and `complete` is false.
// - read_mcap_indexed(): from the Footer back to the summary, then through the
//   chunk indexes and message indexes to each message, as seeking readers do.
//   Needs a complete file.
//
// Both check every CRC the file carries and never throw on bad bytes: each
// problem is appended to `errors` and reading stops or skips as it must.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace rig::record {

//! A Schema record.
struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

//! A Channel record.
struct McapChannel {
  std::uint16_t id = 0, schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

//! A Message record.
struct McapMessage {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::string data;
};

//! A Statistics record.
struct McapStatistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

//! A ChunkIndex record.
struct McapChunkIndex {
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::uint64_t chunk_start_offset = 0, chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};

//! What a read found.
struct McapReadResult {
  bool complete = false;  //!< footer and trailing magic present and valid
  std::string profile, library;
  std::map<std::uint16_t, McapSchema> schemas;
  std::map<std::uint16_t, McapChannel> channels;
  std::vector<McapMessage> messages;  //!< file order (stream) or log-time order (indexed)
  std::optional<McapStatistics> statistics;
  std::vector<McapChunkIndex> chunk_indexes;
  std::uint32_t chunk_count = 0;          //!< Chunk records read
  std::uint32_t message_index_count = 0;  //!< MessageIndex records read
  bool data_end_seen = false;
  std::uint64_t valid_bytes = 0;  //!< end of the last complete record (stream)
  std::vector<std::string> errors;

  //! Messages per channel id.
  std::map<std::uint16_t, std::uint64_t> counts_by_channel() const;
  //! Messages per topic.
  std::map<std::string, std::uint64_t> counts_by_topic() const;
};

//! Reads `file` sequentially (see above).
McapReadResult read_mcap_stream(std::span<const std::uint8_t> file);
//! Reads `file` through its footer, summary and indexes (see above).
McapReadResult read_mcap_indexed(std::span<const std::uint8_t> file);
//! The whole file; throws std::system_error if it cannot be read.
std::vector<std::uint8_t> read_file_bytes(const std::filesystem::path& path);

}  // namespace rig::record
