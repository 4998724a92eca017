// recover_mcap(): a cut recording becomes a complete one with the messages of
// its complete chunks; a complete recording comes out byte for byte the same.
#include "rig/record/recover.hpp"

#include <gtest/gtest.h>

#include "rig/record/mcap_reader.hpp"
#include "synthetic_run.hpp"
#include "test_files.hpp"

namespace rig::record {
namespace {

std::vector<std::uint8_t> synthetic_file(const std::filesystem::path& path, std::uint64_t steps) {
  Recorder rec(path);
  const auto c = testing::add_synthetic_channels(rec);
  for (std::uint64_t step = 0; step < steps; ++step) testing::write_synthetic_step(rec, c, step);
  rec.close();
  return read_file_bytes(path);
}

TEST(RecoverMcap, CompleteRecordingIsReproducedExactly) {
  const auto dir = testing::scratch_dir();
  const auto original = synthetic_file(dir / "a.mcap", 420);
  const auto result = recover_mcap(original, dir / "b.mcap");
  EXPECT_TRUE(result.input_was_complete);
  EXPECT_TRUE(result.errors.empty());
  EXPECT_EQ(result.channels, 3u);
  EXPECT_TRUE(read_file_bytes(dir / "b.mcap") == original);
}

TEST(RecoverMcap, CutRecordingBecomesIndexed) {
  const auto dir = testing::scratch_dir();
  const auto original = synthetic_file(dir / "a.mcap", 420);
  for (std::size_t cut :
       {std::size_t{200}, original.size() / 3, original.size() / 2, original.size() - 40}) {
    const std::span<const std::uint8_t> part(original.data(), cut);
    const auto stream = read_mcap_stream(part);
    const auto result = recover_mcap(part, dir / "r.mcap");
    EXPECT_FALSE(result.input_was_complete);
    EXPECT_EQ(result.messages, stream.messages.size());
    const auto indexed = read_mcap_indexed(read_file_bytes(dir / "r.mcap"));
    ASSERT_TRUE(indexed.complete) << "cut " << cut;
    ASSERT_TRUE(indexed.errors.empty()) << indexed.errors.front();
    EXPECT_EQ(indexed.counts_by_topic(), stream.counts_by_topic()) << "cut " << cut;
    EXPECT_EQ(indexed.channels.size(), cut > 1000 ? 3u : stream.channels.size());
  }
}

}  // namespace
}  // namespace rig::record
