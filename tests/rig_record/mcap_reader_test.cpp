// The readers on damaged files: a file cut at any length (a killed writer)
// and single flipped bytes. Nothing may crash; a cut file yields exactly the
// messages of its complete chunks, in order; CRCs catch flipped bytes.
#include "rig/record/mcap_reader.hpp"

#include <gtest/gtest.h>

#include <random>

#include "rig/record/recorder.hpp"
#include "synthetic_run.hpp"
#include "test_files.hpp"

namespace rig::record {
namespace {

using Bytes = std::vector<std::uint8_t>;

// 1.2 s of the synthetic run in 0.2 s chunks.
Bytes small_recording() {
  const auto path = testing::scratch_dir() / "small.mcap";
  RecorderOptions options;
  options.chunk_duration_ns = 200'000'000;
  Recorder rec(path, options);
  const auto c = testing::add_synthetic_channels(rec);
  for (std::uint64_t step = 0; step < 120; ++step) testing::write_synthetic_step(rec, c, step);
  rec.close();
  return read_file_bytes(path);
}

bool same_message(const McapMessage& a, const McapMessage& b) {
  return a.channel_id == b.channel_id && a.sequence == b.sequence &&
         a.log_time_ns == b.log_time_ns && a.publish_time_ns == b.publish_time_ns &&
         a.data == b.data;
}

TEST(McapReader, CutFilesGiveThePrefixOfCompleteChunks) {
  const Bytes full = small_recording();
  const auto whole = read_mcap_stream(full);
  ASSERT_TRUE(whole.complete);
  ASSERT_TRUE(whole.errors.empty()) << whole.errors.front();
  const auto index = read_mcap_indexed(full);
  ASSERT_EQ(index.chunk_indexes.size(), 6u);
  std::size_t last_count = 0;
  for (std::size_t cut = 0; cut < full.size(); cut += 13) {
    const std::span<const std::uint8_t> part(full.data(), cut);
    const auto read = read_mcap_stream(part);
    EXPECT_FALSE(read.complete);
    EXPECT_FALSE(read.errors.empty());
    ASSERT_LE(read.messages.size(), whole.messages.size());
    for (std::size_t i = 0; i < read.messages.size(); ++i) {
      ASSERT_TRUE(same_message(read.messages[i], whole.messages[i]))
          << "cut " << cut << " msg " << i;
    }
    // Every chunk that ends before the cut is read in full.
    std::size_t expected = 0;
    for (const auto& ci : index.chunk_indexes) {
      if (ci.chunk_start_offset + ci.chunk_length <= cut) {
        for (const auto& m : whole.messages) {
          expected +=
              m.log_time_ns >= ci.message_start_time && m.log_time_ns <= ci.message_end_time;
        }
      }
    }
    EXPECT_EQ(read.messages.size(), expected) << "cut " << cut;
    EXPECT_GE(read.messages.size(), last_count);
    last_count = read.messages.size();
    const auto indexed = read_mcap_indexed(part);
    EXPECT_FALSE(indexed.complete) << "an indexed read needs the footer";
    EXPECT_TRUE(indexed.messages.empty());
  }
}

TEST(McapReader, FlippedBytesAreReportedNotCrashedOn) {
  const Bytes full = small_recording();
  const auto index = read_mcap_indexed(full);
  ASSERT_TRUE(index.errors.empty());
  std::mt19937_64 rng(20170317);
  std::uniform_int_distribution<std::size_t> where(0, full.size() - 1);
  int in_chunk_records = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Bytes bad = full;
    const std::size_t at = where(rng);
    bad[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    const auto stream = read_mcap_stream(bad);
    const auto indexed = read_mcap_indexed(bad);
    for (const auto& ci : index.chunk_indexes) {
      const std::size_t records_begin = ci.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + 8;
      if (at >= records_begin && at < ci.chunk_start_offset + ci.chunk_length) {
        ++in_chunk_records;
        EXPECT_FALSE(stream.errors.empty()) << "flip in chunk records at " << at;
        EXPECT_FALSE(indexed.errors.empty()) << "flip in chunk records at " << at;
      }
    }
    // The data-section CRC (DataEnd) and the summary CRC (Footer) cover every
    // other byte, so some reader must notice any flip.
    EXPECT_FALSE(stream.errors.empty() && indexed.errors.empty())
        << "flip at " << at << " went unnoticed by both readers";
  }
  EXPECT_GT(in_chunk_records, 100) << "most of the file is chunk records";
}

TEST(McapReader, GarbageIsReportedNotCrashedOn) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    Bytes junk(rng() % 300);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    if (trial % 2 == 0 && junk.size() >= 8) {  // valid magic, garbage after
      const std::uint8_t magic[] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
      std::copy(std::begin(magic), std::end(magic), junk.begin());
    }
    EXPECT_FALSE(read_mcap_stream(junk).errors.empty());
    EXPECT_FALSE(read_mcap_indexed(junk).complete);
  }
}

}  // namespace
}  // namespace rig::record
