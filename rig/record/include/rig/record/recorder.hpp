#pragma once
// Writes a run's recording as an MCAP file (layout in mcap_format.hpp and
// docs/recording.md): JSON messages on channels with JSON schemas, batched in
// uncompressed chunks, each followed by its message indexes, and on close a
// summary section (schemas, channels, statistics, chunk indexes) with summary
// offsets so indexed readers can seek.
//
// Crash safety: schemas and channels go to the file as soon as they are
// added; a chunk is closed and written with write(2) once it spans
// `chunk_duration_ns` of simulated time (checked on every write() and on
// advance_to()), so a process killed at simulated time T leaves every message
// logged before the last chunk boundary (> T - chunk_duration) in the file.
// Such a file has no footer: streaming readers read it to its last complete
// chunk (see read_mcap_stream() and docs/recording.md).
//
// Determinism: the file holds only what the caller passes (simulated times,
// payloads) and constants, so the same calls give the same bytes.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_bridge/bytes/crc32.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::record {

//! Tunables of the recorder (models/record/recorder.yaml).
struct RecorderOptions {
  //! Simulated time after a chunk's first message at which the chunk is closed [ns].
  std::uint64_t chunk_duration_ns = 1'000'000'000;
  //! Uncompressed chunk size at which a chunk is closed early [bytes].
  std::uint64_t chunk_size_bytes = 4u << 20;
  //! Call fdatasync(2) after each chunk (survives power loss, not only a killed process).
  bool sync_each_chunk = false;
  //! Header.profile field ("" = no well-known profile).
  std::string profile;
  //! Header.library field; a constant so recordings stay byte-identical.
  std::string library = "hilrig rig_record 1";
};

//! Reads RecorderOptions from a node holding the keys of models/record/recorder.yaml.
RecorderOptions load_recorder_options(const firmware_bridge::params::ParameterNode& node);

//! Handle of a channel returned by Recorder::add_channel.
using ChannelId = std::uint16_t;

//! What a recorder has written so far.
struct RecorderStats {
  std::uint64_t message_count = 0;                         //!< messages accepted
  std::map<ChannelId, std::uint64_t> messages_by_channel;  //!< per channel
  std::uint32_t chunk_count = 0;                           //!< chunks written
  std::uint64_t bytes_written = 0;                         //!< file size so far
  std::uint64_t write_errors = 0;                          //!< failed writes (recording stopped)
};

//! Sees what a Recorder declares and writes, as it does (rig/live publishes
//! it). Called on the recorder's thread inside add_channel() and write(): an
//! implementation must return quickly and never block (copy, queue, return).
class RecorderTap {
 public:
  virtual ~RecorderTap() = default;
  //! Channel `id` was declared (or, from set_tap(), had been).
  virtual void channel_added(ChannelId id, std::string_view topic, std::string_view schema_name,
                             std::string_view json_schema) = 0;
  //! A message was written to `channel` (log time [ns], the JSON payload as stored).
  virtual void message_written(ChannelId channel, std::uint64_t log_time_ns,
                               std::string_view json_payload) = 0;
};

//! MCAP writer with JSON channels; one per output file. Not thread-safe.
class Recorder {
 public:
  //! Creates (truncates) `path` and writes magic and Header; throws std::system_error.
  Recorder(const std::filesystem::path& path, RecorderOptions options = {});
  //! Closes the file properly (as close()) if the caller did not.
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  //! Declares a channel `topic` with message encoding json and a jsonschema
  //! schema; identical (name, schema) pairs share one Schema record. Throws
  //! std::invalid_argument for a repeated topic or after close().
  ChannelId add_channel(std::string_view topic, std::string_view schema_name,
                        std::string_view json_schema);

  //! Logs one JSON message; times are simulated time [ns]. Throws
  //! std::invalid_argument for an unknown channel or after close().
  void write(ChannelId channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::string_view json_payload);

  //! Tells the recorder simulated time has reached `sim_time_ns` [ns]; closes
  //! the open chunk if its window has passed, so quiet channels still get flushed.
  void advance_to(std::uint64_t sim_time_ns);

  //! Writes the open chunk now (if it holds anything).
  void flush_chunk();

  //! Writes the last chunk, DataEnd, the summary and the footer; idempotent.
  void close();

  //! Lets `tap` see every channel (those declared so far at once, in id order)
  //! and every later message; nullptr: none. The tap must outlive its use here.
  //! It changes nothing in the file.
  void set_tap(RecorderTap* tap);

  //! Counters so far.
  const RecorderStats& stats() const { return stats_; }
  //! False once a write to the file failed (later calls are counted, not written).
  bool healthy() const { return fd_ >= 0 && stats_.write_errors == 0; }

 private:
  struct ChannelInfo {
    std::uint16_t schema_id;
    std::string topic;
    std::uint32_t next_sequence = 0;
  };
  struct SchemaInfo {
    std::string name;
    std::string data;
  };
  struct ChunkIndexEntry {
    std::uint64_t start_ns, end_ns, offset, length, index_length, records_size;
    std::map<ChannelId, std::uint64_t> index_offsets;
  };

  void write_bytes(const std::vector<std::uint8_t>& bytes, bool in_data_section);
  void append_schema_record(std::vector<std::uint8_t>& out, std::uint16_t id) const;
  void append_channel_record(std::vector<std::uint8_t>& out, ChannelId id) const;
  std::vector<std::uint8_t> summary_bytes(std::uint64_t summary_start) const;

  RecorderOptions options_;
  int fd_ = -1;
  bool closed_ = false;
  std::uint64_t offset_ = 0;  // bytes written to the file
  firmware_bridge::bytes::Crc32 data_crc_;
  std::vector<SchemaInfo> schemas_;    // id = index + 1
  std::vector<ChannelInfo> channels_;  // id = index + 1
  std::vector<ChunkIndexEntry> chunk_indexes_;
  // Open chunk.
  std::vector<std::uint8_t> chunk_records_;
  std::map<ChannelId, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_first_ns_ = 0, chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  bool have_file_times_ = false;
  std::uint64_t file_start_ns_ = 0, file_end_ns_ = 0;
  RecorderStats stats_;
  RecorderTap* tap_ = nullptr;
};

}  // namespace rig::record
