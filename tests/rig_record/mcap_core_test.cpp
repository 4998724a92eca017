// A recording written by a real writer process, read by the independent
// @mcap/core reader: the indexed reader takes the summary (statistics, chunk
// indexes, summary offsets), checks the summary and chunk CRCs, seeks a time
// window through the message indexes; the streaming reader reads to the footer.
#include <gtest/gtest.h>

#include "node_reader.hpp"
#include "rig/record/mcap_reader.hpp"
#include "subprocess.hpp"
#include "synthetic_run.hpp"
#include "test_files.hpp"

namespace rig::record {
namespace {

using nlohmann::json;

class McapCore : public ::testing::Test {
 protected:
  void SetUp() override {
    reader_dir_ = testing::install_node_reader();
    ASSERT_FALSE(HasFailure()) << "the independent reader is not installed";
    file_ = testing::scratch_dir() / "run.mcap";
    const auto writer = testing::run(
        {(testing::test_program_dir() / "mcap_test_writer").string(), file_.string(), "350"});
    ASSERT_EQ(writer.exit_code, 0);
  }
  std::filesystem::path reader_dir_, file_;
};

TEST_F(McapCore, IndexedReaderReadsSummaryAndAllMessages) {
  const auto r = testing::run_node_reader(reader_dir_, {"indexed", file_.string()});
  ASSERT_EQ(r.exit_code, 0) << r.json.dump();
  const auto expected = testing::synthetic_counts(350);
  const json counts = {{"/truth/mav1", expected.truth},
                       {"/fc/mav1/broadcast", expected.broadcast},
                       {"/mission/mav1/events", expected.events}};
  EXPECT_EQ(r.json["countsByTopic"], counts) << "messages read through the indexes";
  EXPECT_EQ(r.json["statistics"]["channelMessageCounts"], counts) << "Statistics record";
  const std::uint64_t total = expected.truth + expected.broadcast + expected.events;
  EXPECT_EQ(r.json["statistics"]["messageCount"], total);
  EXPECT_EQ(r.json["parsedJson"], total) << "every payload is JSON";
  EXPECT_EQ(r.json["statistics"]["chunkCount"], 4);
  EXPECT_EQ(r.json["chunkIndexCount"], 4);
  EXPECT_EQ(r.json["statistics"]["messageEndTime"], std::to_string(349 * testing::kStepNs));
  EXPECT_EQ(r.json["summaryOffsetOpcodes"], json({3, 4, 8, 11}));
  EXPECT_TRUE(r.json["orderedByLogTime"]);
  EXPECT_NE(r.json["dataSectionCrc"], 0);
  EXPECT_EQ(r.json["dataSectionCrc"], r.json["computedDataSectionCrc"])
      << "DataEnd CRC covers the magic through the last data record";
  ASSERT_EQ(r.json["channels"].size(), 3u);
  for (const auto& c : r.json["channels"]) {
    EXPECT_EQ(c["messageEncoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
  }
  EXPECT_EQ(r.json["header"]["library"], "hilrig rig_record 1");

  // Our own stream reader agrees with the independent reader.
  const auto ours = read_mcap_stream(read_file_bytes(file_));
  ASSERT_TRUE(ours.errors.empty()) << ours.errors.front();
  for (const auto& [topic, n] : ours.counts_by_topic()) EXPECT_EQ(counts[topic], n) << topic;
}

TEST_F(McapCore, IndexedReaderSeeksATimeWindow) {
  const std::uint64_t start = 1'230'000'000, end = 2'455'000'000;  // across a chunk boundary
  const auto r = testing::run_node_reader(
      reader_dir_, {"indexed", file_.string(), std::to_string(start), std::to_string(end)});
  ASSERT_EQ(r.exit_code, 0) << r.json.dump();
  std::map<std::string, std::uint64_t> expected;  // brute force over every message
  const auto all = read_mcap_stream(read_file_bytes(file_));
  for (const auto& m : all.messages) {
    if (m.log_time_ns >= start && m.log_time_ns <= end)
      ++expected[all.channels.at(m.channel_id).topic];
  }
  EXPECT_EQ(expected.at("/truth/mav1"), 123u);
  EXPECT_EQ(r.json["countsByTopic"], json(expected));
}

TEST_F(McapCore, StreamReaderReadsToTheFooter) {
  const auto r = testing::run_node_reader(reader_dir_, {"stream", file_.string()});
  ASSERT_EQ(r.exit_code, 0) << r.json.dump();
  EXPECT_TRUE(r.json["done"]) << "complete file with footer and magic";
  EXPECT_EQ(r.json["bytesRemaining"], 0);
  EXPECT_EQ(r.json["countsByTopic"]["/truth/mav1"], 350);
}

}  // namespace
}  // namespace rig::record

namespace rig::record {
namespace {

TEST(Determinism, TwoWriterProcessesWriteIdenticalBytes) {
  const auto dir = testing::scratch_dir();
  const auto writer = (testing::test_program_dir() / "mcap_test_writer").string();
  ASSERT_EQ(testing::run({writer, (dir / "a.mcap").string(), "500"}).exit_code, 0);
  ASSERT_EQ(testing::run({writer, (dir / "b.mcap").string(), "500"}).exit_code, 0);
  const auto a = read_file_bytes(dir / "a.mcap");
  EXPECT_GT(a.size(), 50000u);
  EXPECT_TRUE(a == read_file_bytes(dir / "b.mcap")) << "different processes, different bytes";
}

}  // namespace
}  // namespace rig::record
