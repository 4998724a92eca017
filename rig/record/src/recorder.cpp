#include "rig/record/recorder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>

#include "rig/record/mcap_format.hpp"

namespace rig::record {

using firmware_bridge::bytes::crc32;
using mcap::ByteWriter;
using mcap::Op;

RecorderOptions load_recorder_options(const firmware_bridge::params::ParameterNode& node) {
  RecorderOptions o;
  o.chunk_duration_ns =
      static_cast<std::uint64_t>(node.number("chunk_duration_s", 1e-3, 1.0) * 1e9);
  o.chunk_size_bytes = static_cast<std::uint64_t>(node.integer("chunk_size_bytes", 1024, 1 << 30));
  o.sync_each_chunk = node.boolean("sync_each_chunk");
  return o;
}

Recorder::Recorder(const std::filesystem::path& path, RecorderOptions options)
    : options_(std::move(options)) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "open " + path.string());
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  w.bytes(std::span<const std::uint8_t>(mcap::kMagic));
  const auto len = w.begin_record(Op::header);
  w.str(options_.profile);
  w.str(options_.library);
  w.end_record(len);
  write_bytes(out, true);
}

Recorder::~Recorder() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; close() only throws for logic errors.
  }
  if (fd_ >= 0) ::close(fd_);
}

void Recorder::write_bytes(const std::vector<std::uint8_t>& bytes, bool in_data_section) {
  if (in_data_section) data_crc_.update(bytes);
  if (fd_ < 0 || stats_.write_errors > 0) {
    ++stats_.write_errors;
    return;
  }
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ++stats_.write_errors;
      return;
    }
    done += static_cast<std::size_t>(n);
  }
  offset_ += bytes.size();
  stats_.bytes_written = offset_;
}

void Recorder::append_schema_record(std::vector<std::uint8_t>& out, std::uint16_t id) const {
  ByteWriter w(out);
  const auto len = w.begin_record(Op::schema);
  w.u16(id);
  w.str(schemas_[id - 1].name);
  w.str("jsonschema");
  w.str(schemas_[id - 1].data);
  w.end_record(len);
}

void Recorder::append_channel_record(std::vector<std::uint8_t>& out, ChannelId id) const {
  const ChannelInfo& c = channels_[id - 1];
  ByteWriter w(out);
  const auto len = w.begin_record(Op::channel);
  w.u16(id);
  w.u16(c.schema_id);
  w.str(c.topic);
  w.str("json");
  w.u32(0);  // metadata: empty map
  w.end_record(len);
}

ChannelId Recorder::add_channel(std::string_view topic, std::string_view schema_name,
                                std::string_view json_schema) {
  if (closed_) throw std::invalid_argument("rig::record::Recorder: add_channel after close");
  for (const auto& c : channels_) {
    if (c.topic == topic) {
      throw std::invalid_argument("rig::record::Recorder: topic '" + std::string(topic) +
                                  "' added twice");
    }
  }
  if (channels_.size() >= 0xFFFF)
    throw std::invalid_argument("rig::record::Recorder: too many channels");
  std::vector<std::uint8_t> out;
  std::uint16_t schema_id = 0;
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    if (schemas_[i].name == schema_name && schemas_[i].data == json_schema) {
      schema_id = static_cast<std::uint16_t>(i + 1);
    }
  }
  if (schema_id == 0) {
    schemas_.push_back({std::string(schema_name), std::string(json_schema)});
    schema_id = static_cast<std::uint16_t>(schemas_.size());
    append_schema_record(out, schema_id);
  }
  channels_.push_back({schema_id, std::string(topic)});
  const auto id = static_cast<ChannelId>(channels_.size());
  append_channel_record(out, id);
  stats_.messages_by_channel[id] = 0;
  // Straight into the data section (before any chunk that uses it), so a
  // killed run still declares every channel.
  write_bytes(out, true);
  if (tap_) tap_->channel_added(id, topic, schema_name, json_schema);
  return id;
}

void Recorder::set_tap(RecorderTap* tap) {
  tap_ = tap;
  if (!tap_) return;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const SchemaInfo& schema = schemas_[channels_[i].schema_id - 1];
    tap_->channel_added(static_cast<ChannelId>(i + 1), channels_[i].topic, schema.name,
                        schema.data);
  }
}

void Recorder::write(ChannelId channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
                     std::string_view json_payload) {
  if (closed_) throw std::invalid_argument("rig::record::Recorder: write after close");
  if (channel == 0 || channel > channels_.size()) {
    throw std::invalid_argument("rig::record::Recorder: unknown channel " +
                                std::to_string(channel));
  }
  if (!chunk_records_.empty() && log_time_ns >= chunk_first_ns_ + options_.chunk_duration_ns) {
    flush_chunk();
  }
  if (chunk_records_.empty()) {
    chunk_first_ns_ = chunk_start_ns_ = chunk_end_ns_ = log_time_ns;
  }
  chunk_index_[channel].emplace_back(log_time_ns, chunk_records_.size());
  ByteWriter w(chunk_records_);
  const auto len = w.begin_record(Op::message);
  w.u16(channel);
  w.u32(channels_[channel - 1].next_sequence++);
  w.u64(log_time_ns);
  w.u64(publish_time_ns);
  w.bytes(json_payload);
  w.end_record(len);
  chunk_start_ns_ = std::min(chunk_start_ns_, log_time_ns);
  chunk_end_ns_ = std::max(chunk_end_ns_, log_time_ns);
  if (!have_file_times_) file_start_ns_ = file_end_ns_ = log_time_ns;
  have_file_times_ = true;
  file_start_ns_ = std::min(file_start_ns_, log_time_ns);
  file_end_ns_ = std::max(file_end_ns_, log_time_ns);
  ++stats_.message_count;
  ++stats_.messages_by_channel[channel];
  if (tap_) tap_->message_written(channel, log_time_ns, json_payload);
  if (chunk_records_.size() >= options_.chunk_size_bytes) flush_chunk();
}

void Recorder::advance_to(std::uint64_t sim_time_ns) {
  if (!closed_ && !chunk_records_.empty() &&
      sim_time_ns >= chunk_first_ns_ + options_.chunk_duration_ns) {
    flush_chunk();
  }
}

void Recorder::flush_chunk() {
  if (chunk_records_.empty()) return;
  std::vector<std::uint8_t> out;
  out.reserve(chunk_records_.size() + 128);
  ByteWriter w(out);
  const auto len = w.begin_record(Op::chunk);
  w.u64(chunk_start_ns_);
  w.u64(chunk_end_ns_);
  w.u64(chunk_records_.size());
  w.u32(crc32(chunk_records_));
  w.str("");  // no compression
  w.u64(chunk_records_.size());
  w.bytes(chunk_records_);
  w.end_record(len);
  ChunkIndexEntry entry{
      chunk_start_ns_, chunk_end_ns_, offset_, out.size(), 0, chunk_records_.size(), {}};
  for (const auto& [channel, index] : chunk_index_) {  // ascending channel id
    entry.index_offsets[channel] = offset_ + out.size();
    const auto index_len = w.begin_record(Op::message_index);
    w.u16(channel);
    w.u32(static_cast<std::uint32_t>(index.size() * 16));
    for (const auto& [time_ns, record_offset] : index) {
      w.u64(time_ns);
      w.u64(record_offset);
    }
    w.end_record(index_len);
  }
  entry.index_length = out.size() - entry.length;
  write_bytes(out, true);  // one write(2) for chunk and its indexes
  if (options_.sync_each_chunk && fd_ >= 0) ::fdatasync(fd_);
  chunk_indexes_.push_back(std::move(entry));
  ++stats_.chunk_count;
  chunk_records_.clear();
  chunk_index_.clear();
}

std::vector<std::uint8_t> Recorder::summary_bytes(std::uint64_t summary_start) const {
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  struct Group {
    Op op;
    std::size_t begin, end;
  };
  std::vector<Group> groups;
  auto group = [&](Op op, std::size_t begin) {
    if (out.size() > begin) groups.push_back({op, begin, out.size()});
  };
  std::size_t begin = out.size();
  for (std::size_t i = 0; i < schemas_.size(); ++i) {
    append_schema_record(out, static_cast<std::uint16_t>(i + 1));
  }
  group(Op::schema, begin);
  begin = out.size();
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    append_channel_record(out, static_cast<ChannelId>(i + 1));
  }
  group(Op::channel, begin);
  begin = out.size();
  auto len = w.begin_record(Op::statistics);
  w.u64(stats_.message_count);
  w.u16(static_cast<std::uint16_t>(schemas_.size()));
  w.u32(static_cast<std::uint32_t>(channels_.size()));
  w.u32(0);  // attachments
  w.u32(0);  // metadata
  w.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
  w.u64(have_file_times_ ? file_start_ns_ : 0);
  w.u64(have_file_times_ ? file_end_ns_ : 0);
  auto map = w.begin_u32_length();
  for (const auto& [channel, count] : stats_.messages_by_channel) {
    w.u16(channel);
    w.u64(count);
  }
  w.end_u32_length(map);
  w.end_record(len);
  group(Op::statistics, begin);
  begin = out.size();
  for (const auto& c : chunk_indexes_) {
    len = w.begin_record(Op::chunk_index);
    w.u64(c.start_ns);
    w.u64(c.end_ns);
    w.u64(c.offset);
    w.u64(c.length);
    map = w.begin_u32_length();
    for (const auto& [channel, offset] : c.index_offsets) {
      w.u16(channel);
      w.u64(offset);
    }
    w.end_u32_length(map);
    w.u64(c.index_length);
    w.str("");
    w.u64(c.records_size);  // compressed size == uncompressed size
    w.u64(c.records_size);
    w.end_record(len);
  }
  group(Op::chunk_index, begin);
  const std::uint64_t offsets_start = summary_start + out.size();
  for (const Group& g : groups) {
    len = w.begin_record(Op::summary_offset);
    w.u8(static_cast<std::uint8_t>(g.op));
    w.u64(summary_start + g.begin);
    w.u64(g.end - g.begin);
    w.end_record(len);
  }
  // Footer; its CRC covers the summary and the footer up to summary_offset_start.
  // The length is written directly (not patched) because the CRC covers it.
  w.u8(static_cast<std::uint8_t>(Op::footer));
  w.u64(mcap::kFooterRecordSize - mcap::kRecordPrefixSize);
  w.u64(summary_start);
  w.u64(offsets_start);
  w.u32(crc32(out));
  w.bytes(std::span<const std::uint8_t>(mcap::kMagic));
  return out;
}

void Recorder::close() {
  if (closed_) return;
  flush_chunk();
  std::vector<std::uint8_t> out;
  ByteWriter w(out);
  const auto len = w.begin_record(Op::data_end);
  w.u32(data_crc_.value());
  w.end_record(len);
  write_bytes(out, false);
  write_bytes(summary_bytes(offset_), false);
  if (fd_ >= 0) ::fdatasync(fd_);
  closed_ = true;
}

}  // namespace rig::record
