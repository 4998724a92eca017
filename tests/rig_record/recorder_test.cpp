// Recorder against the MCAP specification: the bytes of a small file built by
// hand from the spec's record tables, chunking by simulated time and size,
// what readers find, and byte-identical output for identical calls.
#include "rig/record/recorder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "firmware_bridge/bytes/crc32.hpp"
#include "rig/record/mcap_reader.hpp"
#include "synthetic_run.hpp"
#include "test_files.hpp"

namespace rig::record {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;
using firmware_bridge::bytes::crc32;

// Spec serialisation written out independently of mcap::ByteWriter.
void le(Bytes& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>((v >> (8 * i)) & 0xFF));
}
void str(Bytes& b, const std::string& s) {
  le(b, s.size(), 4);
  b.insert(b.end(), s.begin(), s.end());
}
void record(Bytes& b, std::uint8_t op, const Bytes& content) {
  b.push_back(op);
  le(b, content.size(), 8);
  b.insert(b.end(), content.begin(), content.end());
}

TEST(Recorder, SmallFileIsExactlyTheSpecLayout) {
  const auto path = testing::scratch_dir() / "small.mcap";
  RecorderOptions options;
  options.library = "lib";
  {
    Recorder rec(path, options);
    const ChannelId ch = rec.add_channel("/a", "S", "{}");
    EXPECT_EQ(ch, 1);
    rec.write(ch, 5, 4, R"({"x":1})");
    rec.close();
  }
  const Bytes magic = {0x89, 0x4D, 0x43, 0x41, 0x50, 0x30, 0x0D, 0x0A};
  Bytes f = magic;
  record(f, 0x01, [] {
    Bytes c;
    str(c, "");
    str(c, "lib");
    return c;
  }());
  Bytes schema;
  le(schema, 1, 2), str(schema, "S"), str(schema, "jsonschema"), str(schema, "{}");
  Bytes channel;
  le(channel, 1, 2), le(channel, 1, 2), str(channel, "/a"), str(channel, "json"), le(channel, 0, 4);
  record(f, 0x03, schema);
  record(f, 0x04, channel);
  Bytes message;
  le(message, 1, 2), le(message, 0, 4), le(message, 5, 8), le(message, 4, 8);
  for (char c : std::string(R"({"x":1})")) message.push_back(static_cast<std::uint8_t>(c));
  Bytes records;
  record(records, 0x05, message);
  ASSERT_EQ(records.size(), 9u + 2 + 4 + 8 + 8 + 7);
  Bytes chunk;
  le(chunk, 5, 8), le(chunk, 5, 8), le(chunk, records.size(), 8);
  le(chunk, crc32(records), 4), str(chunk, ""), le(chunk, records.size(), 8);
  chunk.insert(chunk.end(), records.begin(), records.end());
  const std::uint64_t chunk_offset = f.size();
  record(f, 0x06, chunk);
  const std::uint64_t index_offset = f.size();
  Bytes index;
  le(index, 1, 2), le(index, 16, 4), le(index, 5, 8), le(index, 0, 8);
  record(f, 0x07, index);
  const std::uint64_t index_length = f.size() - index_offset;
  record(f, 0x0F, [&] {
    Bytes c;
    le(c, crc32(f), 4);
    return c;
  }());
  const std::uint64_t summary_start = f.size();
  record(f, 0x03, schema);
  const std::uint64_t channels_start = f.size();
  record(f, 0x04, channel);
  const std::uint64_t stats_start = f.size();
  Bytes stats;
  le(stats, 1, 8), le(stats, 1, 2), le(stats, 1, 4), le(stats, 0, 4), le(stats, 0, 4);
  le(stats, 1, 4), le(stats, 5, 8), le(stats, 5, 8), le(stats, 10, 4), le(stats, 1, 2);
  le(stats, 1, 8);
  record(f, 0x0B, stats);
  const std::uint64_t chunk_index_start = f.size();
  Bytes ci;
  le(ci, 5, 8), le(ci, 5, 8), le(ci, chunk_offset, 8), le(ci, 9 + chunk.size(), 8);
  le(ci, 10, 4), le(ci, 1, 2), le(ci, index_offset, 8), le(ci, index_length, 8);
  str(ci, ""), le(ci, records.size(), 8), le(ci, records.size(), 8);
  record(f, 0x08, ci);
  const std::uint64_t offsets_start = f.size();
  const std::uint64_t group_starts[] = {summary_start, channels_start, stats_start,
                                        chunk_index_start, offsets_start};
  const std::uint8_t group_ops[] = {0x03, 0x04, 0x0B, 0x08};
  for (int g = 0; g < 4; ++g) {
    Bytes so;
    so.push_back(group_ops[g]);
    le(so, group_starts[g], 8), le(so, group_starts[g + 1] - group_starts[g], 8);
    record(f, 0x0E, so);
  }
  f.push_back(0x02);
  le(f, 20, 8), le(f, summary_start, 8), le(f, offsets_start, 8);
  le(f, crc32(std::span(f).subspan(summary_start)), 4);
  f.insert(f.end(), magic.begin(), magic.end());

  const Bytes written = read_file_bytes(path);
  ASSERT_EQ(written.size(), f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    ASSERT_EQ(written[i], f[i]) << "first difference at byte " << i;
  }
}

// Reads a little-endian field at `at` of `b` (independent of the library's reader).
std::uint64_t field(const Bytes& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | b[at + i];
  return v;
}

TEST(Recorder, CrcsOfAMultiChunkFileCoverTheSpecifiedRanges) {
  const auto path = testing::scratch_dir() / "crc.mcap";
  {
    Recorder rec(path);
    const auto c = testing::add_synthetic_channels(rec);
    for (std::uint64_t step = 0; step < 530; ++step) testing::write_synthetic_step(rec, c, step);
  }
  const Bytes f = read_file_bytes(path);
  // Footer: the 29 bytes before the trailing magic.
  const std::size_t footer = f.size() - 8 - 29;
  ASSERT_EQ(f[footer], 0x02);
  ASSERT_EQ(field(f, footer + 1, 8), 20u);
  const std::size_t summary_start = field(f, footer + 9, 8);
  EXPECT_EQ(field(f, footer + 25, 4),
            crc32(std::span(f).subspan(summary_start, footer + 25 - summary_start)))
      << "summary_crc: summary start through summary_offset_start";
  // DataEnd: the 13 bytes before the summary.
  const std::size_t data_end = summary_start - 13;
  ASSERT_EQ(f[data_end], 0x0F);
  EXPECT_EQ(field(f, data_end + 9, 4), crc32(std::span(f).first(data_end)))
      << "data_section_crc: leading magic up to DataEnd";
  // Every chunk of the data section: walk the records from the Header on.
  int chunks = 0;
  for (std::size_t at = 8; at < data_end;) {
    const std::uint64_t len = field(f, at + 1, 8);
    if (f[at] == 0x06) {
      const std::size_t c = at + 9;
      const std::uint64_t records_len = field(f, c + 8 + 8 + 8 + 4 + 4, 8);
      EXPECT_EQ(field(f, c + 16, 8), records_len) << "uncompressed_size";
      const auto records = std::span(f).subspan(c + 40, records_len);
      EXPECT_EQ(field(f, c + 24, 4), crc32(records)) << "uncompressed_crc of chunk " << chunks;
      EXPECT_EQ(len, 40 + records_len);
      ++chunks;
    }
    at += 9 + len;
  }
  EXPECT_EQ(chunks, 6);
}

TEST(Recorder, EmptyRecordingIsAValidFile) {
  const auto path = testing::scratch_dir() / "empty.mcap";
  { Recorder rec(path); }  // the destructor closes
  const Bytes bytes = read_file_bytes(path);
  const auto indexed = read_mcap_indexed(bytes);
  EXPECT_TRUE(indexed.complete);
  EXPECT_TRUE(indexed.errors.empty()) << indexed.errors.front();
  ASSERT_TRUE(indexed.statistics);
  EXPECT_EQ(indexed.statistics->message_count, 0u);
  EXPECT_EQ(indexed.statistics->message_start_time, 0u);
}

TEST(Recorder, ChunksSpanLessThanTheChunkDurationOfSimulatedTime) {
  const auto path = testing::scratch_dir() / "chunks.mcap";
  {
    Recorder rec(path);
    const auto c = testing::add_synthetic_channels(rec);
    for (std::uint64_t step = 0; step < 350; ++step) testing::write_synthetic_step(rec, c, step);
    EXPECT_EQ(rec.stats().chunk_count, 3u) << "seconds 0, 1 and 2 closed by advance_to";
  }
  const auto read = read_mcap_indexed(read_file_bytes(path));
  ASSERT_TRUE(read.errors.empty()) << read.errors.front();
  ASSERT_EQ(read.chunk_indexes.size(), 4u);
  for (std::size_t i = 0; i < read.chunk_indexes.size(); ++i) {
    const auto& ci = read.chunk_indexes[i];
    EXPECT_EQ(ci.message_start_time, i * 1'000'000'000ull);
    EXPECT_LT(ci.message_end_time - ci.message_start_time, 1'000'000'000ull);
    EXPECT_EQ(ci.message_index_offsets.size(), 3u) << "every channel has messages in every second";
  }
  EXPECT_EQ(read.chunk_indexes.back().message_end_time, 349 * testing::kStepNs);
}

TEST(Recorder, AdvanceToWritesAChunkWithoutFurtherMessages) {
  const auto path = testing::scratch_dir() / "quiet.mcap";
  Recorder rec(path);
  const auto ch = rec.add_channel("/quiet", "Q", "{}");
  rec.write(ch, 2'000'000'000, 2'000'000'000, "{}");
  const auto size_before = fs::file_size(path);
  rec.advance_to(2'999'999'999);
  EXPECT_EQ(fs::file_size(path), size_before) << "window not over yet";
  rec.advance_to(3'000'000'000);
  EXPECT_EQ(rec.stats().chunk_count, 1u);
  EXPECT_GT(fs::file_size(path), size_before);
  const auto stream = read_mcap_stream(read_file_bytes(path));
  EXPECT_FALSE(stream.complete);
  ASSERT_EQ(stream.messages.size(), 1u) << "the message is on disk before close()";
  EXPECT_EQ(stream.messages[0].log_time_ns, 2'000'000'000u);
}

TEST(Recorder, ChunkClosesEarlyAtTheSizeLimit) {
  const auto path = testing::scratch_dir() / "size.mcap";
  RecorderOptions options;
  options.chunk_size_bytes = 1024;
  Recorder rec(path, options);
  const auto ch = rec.add_channel("/big", "B", "{}");
  const std::string payload = "\"" + std::string(98, 'x') + "\"";  // 131-byte records
  for (int i = 0; i < 100; ++i) rec.write(ch, 7, 7, payload);
  rec.close();
  EXPECT_EQ(rec.stats().chunk_count, 13u) << "8 records of 131 bytes reach 1024 bytes";
  const auto read = read_mcap_indexed(read_file_bytes(path));
  ASSERT_TRUE(read.errors.empty()) << read.errors.front();
  EXPECT_EQ(read.messages.size(), 100u);
  for (std::size_t i = 0; i < read.messages.size(); ++i) {
    EXPECT_EQ(read.messages[i].sequence, i) << "per-channel sequence, in order";
  }
}

TEST(Recorder, StreamAndIndexedReadersFindWhatWasWritten) {
  const auto path = testing::scratch_dir() / "synthetic.mcap";
  RecorderStats stats;
  {
    Recorder rec(path);
    const auto c = testing::add_synthetic_channels(rec);
    for (std::uint64_t step = 0; step < 250; ++step) testing::write_synthetic_step(rec, c, step);
    rec.close();
    stats = rec.stats();
  }
  const auto expected = testing::synthetic_counts(250);
  const Bytes bytes = read_file_bytes(path);
  for (const auto& read : {read_mcap_stream(bytes), read_mcap_indexed(bytes)}) {
    EXPECT_TRUE(read.complete);
    EXPECT_TRUE(read.errors.empty()) << read.errors.front();
    EXPECT_EQ(read.library, "hilrig rig_record 1");
    const auto counts = read.counts_by_topic();
    EXPECT_EQ(counts.at("/truth/mav1"), expected.truth);
    EXPECT_EQ(counts.at("/fc/mav1/broadcast"), expected.broadcast);
    EXPECT_EQ(counts.at("/mission/mav1/events"), expected.events);
    ASSERT_EQ(read.channels.size(), 3u);
    EXPECT_EQ(read.channels.at(1).message_encoding, "json");
    ASSERT_EQ(read.schemas.size(), 2u) << "two channels share rig.Pose";
    EXPECT_EQ(read.schemas.at(1).encoding, "jsonschema");
    EXPECT_EQ(read.messages.back().log_time_ns, 249 * testing::kStepNs);
    EXPECT_EQ(read.messages.front().data, testing::pose_json(0, 0.0));
    ASSERT_TRUE(read.statistics);
    EXPECT_EQ(read.statistics->message_count, stats.message_count);
    EXPECT_EQ(read.statistics->channel_message_counts, stats.messages_by_channel);
    EXPECT_EQ(read.statistics->chunk_count, 3u);
    EXPECT_EQ(read.statistics->message_end_time, 249 * testing::kStepNs);
  }
}

TEST(Recorder, SameCallsGiveIdenticalBytes) {
  const auto dir = testing::scratch_dir();
  auto run = [&](const std::string& name, std::uint64_t changed_step) {
    Recorder rec(dir / name);
    const auto c = testing::add_synthetic_channels(rec);
    for (std::uint64_t step = 0; step < 300; ++step) {
      testing::write_synthetic_step(rec, c, step);
      if (step == changed_step) rec.write(c.events, step * testing::kStepNs, 0, R"({"extra":1})");
    }
    rec.close();
    return read_file_bytes(dir / name);
  };
  const Bytes a = run("a.mcap", 1000);
  const Bytes b = run("b.mcap", 1000);
  EXPECT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == b) << "same calls, different bytes";
  EXPECT_FALSE(a == run("c.mcap", 123)) << "one extra message must change the file";
}

// What a tap (the live view) sees: the channels declared before set_tap at
// once and later ones as they come, each message as stored; the file is the
// same as without it.
TEST(Recorder, ATapSeesEveryChannelAndMessageAndChangesNothing) {
  struct Seen : RecorderTap {
    std::vector<std::string> channels, messages;
    void channel_added(ChannelId id, std::string_view topic, std::string_view schema_name,
                       std::string_view json_schema) override {
      channels.push_back(std::to_string(id) + " " + std::string(topic) + " " +
                         std::string(schema_name) + " " + std::string(json_schema));
    }
    void message_written(ChannelId channel, std::uint64_t log_time_ns,
                         std::string_view json_payload) override {
      messages.push_back(std::to_string(channel) + "@" + std::to_string(log_time_ns) + " " +
                         std::string(json_payload));
    }
  };
  const auto dir = testing::scratch_dir();
  auto run = [&](const std::string& name, RecorderTap* tap) {
    Recorder rec(dir / name);
    const auto a = rec.add_channel("/a", "A", R"({"type":"object"})");
    const auto b = rec.add_channel("/b", "A", R"({"type":"object"})");  // shares the schema
    rec.set_tap(tap);
    const auto c = rec.add_channel("/c", "C", "{}");
    rec.write(a, 5, 5, R"({"x":1})");
    rec.write(c, 7, 7, R"({"y":2})");
    rec.write(b, 2'000'000'000, 2'000'000'000, R"({"z":3})");
    rec.close();
    return read_file_bytes(dir / name);
  };
  Seen seen;
  const Bytes tapped = run("tapped.mcap", &seen);
  EXPECT_TRUE(tapped == run("plain.mcap", nullptr)) << "the tap changed the file";
  EXPECT_EQ(seen.channels, (std::vector<std::string>{R"(1 /a A {"type":"object"})",
                                                     R"(2 /b A {"type":"object"})", "3 /c C {}"}));
  EXPECT_EQ(seen.messages, (std::vector<std::string>{R"(1@5 {"x":1})", R"(3@7 {"y":2})",
                                                     R"(2@2000000000 {"z":3})"}));
}

TEST(Recorder, MisuseIsRejected) {
  Recorder rec(testing::scratch_dir() / "misuse.mcap");
  const auto ch = rec.add_channel("/x", "X", "{}");
  EXPECT_THROW(rec.add_channel("/x", "Y", "{}"), std::invalid_argument);
  EXPECT_THROW(rec.write(0, 0, 0, "{}"), std::invalid_argument);
  EXPECT_THROW(rec.write(ch + 1, 0, 0, "{}"), std::invalid_argument);
  rec.close();
  EXPECT_THROW(rec.write(ch, 0, 0, "{}"), std::invalid_argument);
  EXPECT_TRUE(rec.healthy());
}

TEST(Recorder, UnwritablePathThrows) {
  EXPECT_THROW(Recorder("/nonexistent-dir/x.mcap"), std::system_error);
}

TEST(Recorder, OptionsComeFromTheModelsFile) {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  ASSERT_NE(source, nullptr);
  const auto root = firmware_bridge::params::ParameterNode::load_file(
      fs::path(source) / "models/record/recorder.yaml");
  const auto options = load_recorder_options(root.child("recorder"));
  EXPECT_EQ(options.chunk_duration_ns, 1'000'000'000u) << "at most one second lost on a kill";
  EXPECT_GE(options.chunk_size_bytes, 1024u);
  const auto bad = firmware_bridge::params::ParameterNode::load_text(
      "chunk_duration_s: 2.0\nchunk_size_bytes: 4096\nsync_each_chunk: false\n", "bad.yaml");
  EXPECT_THROW(load_recorder_options(bad), firmware_bridge::params::ParameterError);
}

}  // namespace
}  // namespace rig::record
