// A writer process killed with SIGKILL mid-run (fork + exec of
// mcap_test_writer --forever, killed at seeded random simulated times): the
// file it leaves has every message logged at least one chunk duration (1 s of
// simulated time) before the last time the writer reported, with no gap and
// no corruption; our stream reader and @mcap/core's McapStreamReader read the
// same messages; McapIndexedReader refuses the file (no footer), as documented,
// and opens it after recover_mcap().
#include <gtest/gtest.h>

#include <random>

#include "node_reader.hpp"
#include "rig/record/mcap_reader.hpp"
#include "rig/record/recover.hpp"
#include "subprocess.hpp"
#include "synthetic_run.hpp"
#include "test_files.hpp"

namespace rig::record {
namespace {

// What the synthetic writer puts in message `sequence` of `channel` (1, 2, 3).
void expect_synthetic_message(const McapMessage& m) {
  const std::uint64_t step_of_seq[] = {0, 1, 2, 10};
  const std::uint64_t step = m.sequence * step_of_seq[m.channel_id];
  const std::uint64_t t_ns = step * testing::kStepNs;
  ASSERT_EQ(m.log_time_ns, t_ns) << "channel " << m.channel_id << " seq " << m.sequence;
  if (m.channel_id == 1) {
    EXPECT_EQ(m.data, testing::pose_json(t_ns, 0.0));
  } else if (m.channel_id == 2) {
    EXPECT_EQ(m.data, testing::pose_json(t_ns, 0.01));
  }
}

struct KillCase {
  std::uint64_t seed;
  unsigned sleep_us;  // per 10 ms step; 0 = as fast as possible
  friend void PrintTo(const KillCase& k, std::ostream* os) {
    *os << "seed " << k.seed << ", sleep " << k.sleep_us << " us per step";
  }
};

class KilledWriter : public ::testing::TestWithParam<KillCase> {};

TEST_P(KilledWriter, LeavesAReadableFileMissingAtMostOneSecond) {
  const auto reader_dir = testing::install_node_reader();
  ASSERT_FALSE(HasFailure()) << "the independent reader is not installed";
  const auto file = testing::scratch_dir() / "killed.mcap";
  std::mt19937_64 rng(GetParam().seed);
  const std::uint64_t kill_at_ns =
      std::uniform_int_distribution<std::uint64_t>(150, 450)(rng) * testing::kStepNs;
  std::uint64_t reported_ns = 0;
  {
    testing::Child writer({(testing::test_program_dir() / "mcap_test_writer").string(),
                           file.string(), "0", "--forever", "--sleep-us",
                           std::to_string(GetParam().sleep_us)});
    while (reported_ns < kill_at_ns) {
      const auto line = writer.read_line();
      ASSERT_TRUE(line) << "writer ended before it was killed";
      reported_ns = std::stoull(*line);
    }
    writer.kill();
    const int status = writer.wait();
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  }
  const auto bytes = read_file_bytes(file);
  const auto ours = read_mcap_stream(bytes);
  ASSERT_FALSE(ours.complete);
  for (const auto& e : ours.errors) {
    EXPECT_TRUE(e.rfind("no Footer", 0) == 0 || e.rfind("truncated", 0) == 0) << e;
  }
  ASSERT_EQ(ours.channels.size(), 3u) << "channels are on disk from the start";
  // No gap: per channel, sequences 0, 1, 2, ... with the synthetic content.
  std::map<std::uint16_t, std::uint32_t> next_seq;
  for (const auto& m : ours.messages) {
    ASSERT_EQ(m.sequence, next_seq[m.channel_id]++) << "gap on channel " << m.channel_id;
    expect_synthetic_message(m);
  }
  // Nothing older than one chunk duration before the last reported time is lost.
  const std::uint64_t safe_steps = (reported_ns - 1'000'000'000) / testing::kStepNs;
  const auto need = testing::synthetic_counts(safe_steps);
  const auto counts = ours.counts_by_topic();
  EXPECT_GE(counts.at("/truth/mav1"), need.truth) << "reported " << reported_ns << " ns";
  EXPECT_GE(counts.at("/fc/mav1/broadcast"), need.broadcast);
  EXPECT_GE(counts.at("/mission/mav1/events"), need.events);
  RecordProperty("reported_ns", std::to_string(reported_ns));
  RecordProperty("messages_kept", std::to_string(ours.messages.size()));

  // The independent streaming reader reads the same messages from the killed file.
  const auto stream = testing::run_node_reader(reader_dir, {"stream", file.string()});
  ASSERT_EQ(stream.exit_code, 0) << stream.json.dump();
  EXPECT_FALSE(stream.json["done"]) << "no footer";
  for (const auto& [topic, n] : counts) EXPECT_EQ(stream.json["countsByTopic"][topic], n) << topic;
  // The indexed reader needs the footer: it refuses the file.
  const auto indexed = testing::run_node_reader(reader_dir, {"indexed", file.string()});
  EXPECT_EQ(indexed.exit_code, 1);
  EXPECT_TRUE(indexed.json.contains("error"));

  // Recovered, the file opens in the indexed reader with the same messages.
  const auto fixed = file.parent_path() / "recovered.mcap";
  const auto recovered = recover_mcap(bytes, fixed);
  EXPECT_EQ(recovered.messages, ours.messages.size());
  EXPECT_FALSE(recovered.input_was_complete);
  const auto reopened = testing::run_node_reader(reader_dir, {"indexed", fixed.string()});
  ASSERT_EQ(reopened.exit_code, 0) << reopened.json.dump();
  for (const auto& [topic, n] : counts) {
    EXPECT_EQ(reopened.json["countsByTopic"][topic], n) << topic;
    EXPECT_EQ(reopened.json["statistics"]["channelMessageCounts"][topic], n) << topic;
  }
  const auto again = read_mcap_indexed(read_file_bytes(fixed));
  ASSERT_TRUE(again.errors.empty()) << again.errors.front();
  ASSERT_EQ(again.messages.size(), ours.messages.size());
  for (std::size_t i = 0; i < again.messages.size(); ++i) {
    EXPECT_EQ(again.messages[i].data, ours.messages[i].data) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(SeededKills, KilledWriter,
                         ::testing::Values(KillCase{1, 300}, KillCase{2, 300}, KillCase{3, 100},
                                           KillCase{4, 0}),
                         [](const auto& kill) { return "seed" + std::to_string(kill.param.seed); });

}  // namespace
}  // namespace rig::record
