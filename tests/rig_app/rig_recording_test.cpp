// The recording of a real `rig run` (rig and autonomy processes over ptys, in
// lockstep): run.mcap holds every channel at its rate, the independent
// @mcap/core reader counts what result.json says was written and finds every
// message conforming to its channel's schema, two runs with the same seed write
// identical bytes, and a run killed with SIGKILL leaves a file the streaming
// readers open with at most the last second missing. The Foxglove channels
// (/tf, /scene, /paths, /log and the camera images at 5 Hz) are checked
// against the schemas Foxglove publishes (@foxglove/schemas) and the truth.
//
//   ctest --test-dir build -R RigRecording --output-on-failure
#include <gtest/gtest.h>
#include <signal.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "node_reader.hpp"
#include "rig/record/mcap_reader.hpp"
#include "rig/supervisor/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using rig::record::McapReadResult;
using rig::record::read_file_bytes;
using rig::supervisor::ChildProcess;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
const fs::path kBinary = HILRIG_TEST_BINARY_DIR;
const fs::path kScenario = kSource / "tests/rig_app/data/c1_landing_short.yaml";

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig-rec-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> rig_argv(const fs::path& out) {
  return {(kBinary / "bin/rig").string(),
          "run",
          kScenario.string(),
          "--out",
          out.string(),
          "--plot-script",
          "",
          "--camera-scale",
          "0.25",  // small frames: the images are checked, not their detail
          "--record-cameras",
          "5"};
}

// Where two recordings first differ, as a sentence: the message (topic, sequence,
// log time) and both payloads, or the record structure.
std::string first_difference(const std::vector<std::uint8_t>& a,
                             const std::vector<std::uint8_t>& b) {
  const auto ra = rig::record::read_mcap_stream(a), rb = rig::record::read_mcap_stream(b);
  std::ostringstream s;
  s << "sizes " << a.size() << " and " << b.size() << "; messages " << ra.messages.size() << " and "
    << rb.messages.size() << ". ";
  const std::size_t n = std::min(ra.messages.size(), rb.messages.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto &x = ra.messages[i], &y = rb.messages[i];
    if (x.channel_id == y.channel_id && x.log_time_ns == y.log_time_ns && x.data == y.data)
      continue;
    s << "file message " << i << ": " << ra.channels.at(x.channel_id).topic << " #" << x.sequence
      << " at " << x.log_time_ns << " ns vs " << rb.channels.at(y.channel_id).topic << " #"
      << y.sequence << " at " << y.log_time_ns << " ns\n  " << x.data << "\n  " << y.data;
    return s.str();
  }
  s << "the messages agree; the difference is in the record structure (chunk boundaries)";
  return s.str();
}

// Two lockstep runs of the short scenario with the same seed, made once for all tests.
class RigRecording : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (int i = 0; i < 2; ++i) {
      runs_[i] = fresh_dir(i == 0 ? "a" : "b");
      ChildProcess rig(
          {.name = "rig", .argv = rig_argv(runs_[i]), .log_path = runs_[i].string() + ".log"});
      status_[i] = rig.wait_for(120s);
    }
  }
  static void TearDownTestSuite() {
    if (::testing::UnitTest::GetInstance()->Passed()) {
      for (const auto& r : runs_) {
        fs::remove_all(r);
        fs::remove(r.string() + ".log");
      }
    }
  }
  void SetUp() override {
    for (int i = 0; i < 2; ++i) {
      ASSERT_TRUE(status_[i]) << "rig run did not finish; "
                              << read_text(runs_[i].string() + ".log");
      ASSERT_EQ(status_[i]->code, 1)
          << "a timeout is exit code 1; " << read_text(runs_[i].string() + ".log");
    }
  }
  static json result(int i) {
    std::ifstream in(runs_[i] / "result.json");
    return json::parse(in);
  }

  static inline fs::path runs_[2];
  static inline std::optional<rig::supervisor::ExitStatus> status_[2];
};

TEST_F(RigRecording, EveryChannelAtItsRateAndTheCountsInResultJson) {
  const auto r = result(0);
  ASSERT_EQ(r["outcome"], "timeout");
  ASSERT_EQ(r["missed_deadlines"], 0);
  const auto& rec = r["recording"];
  EXPECT_EQ(rec["file"], "run.mcap");
  EXPECT_EQ(rec["complete"], true);
  EXPECT_EQ(rec["write_errors"], 0);
  EXPECT_EQ(rec["bytes"], fs::file_size(runs_[0] / "run.mcap"));
  const auto file = rig::record::read_mcap_indexed(read_file_bytes(runs_[0] / "run.mcap"));
  ASSERT_TRUE(file.complete) << (file.errors.empty() ? "" : file.errors.front());
  ASSERT_TRUE(file.errors.empty()) << file.errors.front();
  json counts = json::object();
  for (const auto& [topic, n] : file.counts_by_topic()) counts[topic] = n;
  for (const auto& [id, c] : file.channels) {
    if (!counts.contains(c.topic)) counts[c.topic] = 0;
  }
  EXPECT_EQ(counts, rec["messages"]) << "our own reader agrees with the rig";

  const auto& m = rec["messages"];
  EXPECT_EQ(m.size(), 15u) << "9 rig channels, /tf, /scene, /log, /paths/mav1, two cameras";
  // 15 s: truth at 50 Hz from the end of the first period (20 ms .. 15 s), counters at
  // every whole second (the first period, then 1 s .. 15 s).
  EXPECT_EQ(m["/truth/mav1"], 750);
  EXPECT_EQ(m["/truth/landing_platform"], 750);
  EXPECT_EQ(m["/devices/mav1/fc"], 16);
  EXPECT_EQ(m["/devices/mav1/feet"], 16);
  // Every broadcast of t = 0 .. 15 s at 100 Hz, and every accepted movement frame: the
  // emulator's own counters at the end of the run (the last counter message) agree.
  EXPECT_EQ(m["/fc/mav1/broadcast"], 1501);
  json last_fc;
  for (const auto& msg : file.messages) {
    if (file.channels.at(msg.channel_id).topic == "/devices/mav1/fc")
      last_fc = json::parse(msg.data);
  }
  EXPECT_EQ(m["/fc/mav1/broadcast"], last_fc["counters"]["broadcasts_sent"]);
  EXPECT_EQ(m["/fc/mav1/movement"], last_fc["counters"]["movement_accepted"]);
  EXPECT_EQ(last_fc["counters"]["parser_rejected_frames"], 0);
  EXPECT_EQ(last_fc["link"]["bytes_unread_dropped"], 0);
  EXPECT_GT(m["/fc/mav1/movement"].get<int>(), 600);
  EXPECT_GT(m["/mission/mav1/downlink"].get<int>(), 60);  // 5 Hz once the mission runs
  EXPECT_GE(m["/mission/mav1/events"].get<int>(), 2);     // at least the first states
  EXPECT_EQ(m["/faults"], 0) << "no fault schedule in this scenario";
  // The Foxglove channels: a transform message per truth sample of each body,
  // the scene once, a path every 2 s from the first period (0.02 .. 14.02 s), a
  // log line per mission event, an image per camera every 0.2 s (0, 0.2 .. 15 s).
  EXPECT_EQ(m["/tf"], 1500);
  EXPECT_EQ(m["/scene"], 1);
  EXPECT_EQ(m["/paths/mav1"], 8);
  EXPECT_EQ(m["/log"], m["/mission/mav1/events"]);
  EXPECT_EQ(m["/cameras/mav1/bottom"], 76);
  EXPECT_EQ(m["/cameras/mav1/front"], 76);
  EXPECT_EQ(rec["camera_images_failed"], 0);
  EXPECT_EQ(rec["chunks"], 16) << "one chunk per simulated second, and the one at 15 s";
}

TEST_F(RigRecording, McapCoreCountsWhatTheRigSaysItWroteAndEveryMessageFitsItsSchema) {
  const auto reader = rig::record::testing::install_node_reader();
  ASSERT_FALSE(HasFailure()) << "the independent reader is not installed";
  const auto recording = result(0)["recording"];
  const auto file = (runs_[0] / "run.mcap").string();
  const auto r = rig::record::testing::run_node_reader(reader, {"indexed", file});
  ASSERT_EQ(r.exit_code, 0) << r.json.dump();
  json expected = json::object();  // @mcap/core lists only topics that have messages
  for (const auto& [topic, n] : recording["messages"].items()) {
    if (n.get<int>() > 0) expected[topic] = n;
  }
  EXPECT_EQ(r.json["countsByTopic"], expected) << "messages read through the indexes";
  EXPECT_EQ(r.json["statistics"]["channelMessageCounts"], recording["messages"])
      << "Statistics record (every channel)";
  EXPECT_EQ(r.json["statistics"]["messageCount"], recording["message_count"]);
  EXPECT_EQ(r.json["statistics"]["chunkCount"], recording["chunks"]);
  EXPECT_EQ(r.json["statistics"]["channelCount"], recording["messages"].size());
  EXPECT_EQ(r.json["parsedJson"], recording["message_count"]);
  EXPECT_EQ(r.json["schemaViolations"], 0) << r.json["firstViolations"].dump(2);
  EXPECT_TRUE(r.json["orderedByLogTime"]);
  EXPECT_EQ(r.json["dataSectionCrc"], r.json["computedDataSectionCrc"]);
  for (const auto& c : r.json["channels"]) {
    EXPECT_EQ(c["messageEncoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
  }
  const auto stream = rig::record::testing::run_node_reader(reader, {"stream", file});
  ASSERT_EQ(stream.exit_code, 0) << stream.json.dump();
  EXPECT_TRUE(stream.json["done"]);
  EXPECT_EQ(stream.json["countsByTopic"], expected);
}

// What nobody here wrote: Foxglove's own JSON schemas for its message names
// (@foxglove/schemas, checked with Ajv), and the rig's truth channels for the
// transforms of the 3D scene.
TEST_F(RigRecording, FoxgloveChannelsFitFoxglovesPublishedSchemasAndShowTheTruth) {
  const auto reader = rig::record::testing::install_node_reader();
  ASSERT_FALSE(HasFailure()) << "the independent reader is not installed";
  const auto r = rig::record::testing::run_node_script(reader, "foxglove_check.mjs",
                                                       {(runs_[0] / "run.mcap").string()});
  ASSERT_EQ(r.exit_code, 0) << r.json.dump();
  const json m = result(0)["recording"]["messages"];
  for (const char* topic :
       {"/tf", "/scene", "/log", "/paths/mav1", "/cameras/mav1/bottom", "/cameras/mav1/front"}) {
    EXPECT_EQ(r.json["messages"][topic], m[topic]) << topic << " validated";
  }
  EXPECT_EQ(r.json["violationCount"], 0) << r.json["violations"].dump(2);
  EXPECT_EQ(r.json["tfCompared"], 1500) << "every body transform has its truth message";
  EXPECT_EQ(r.json["tfMismatches"], 0);
  EXPECT_EQ(r.json["frames"], json({"field->landing_platform", "field->mav1", "mav1->mav1/bottom",
                                    "mav1->mav1/front"}));
  EXPECT_EQ(r.json["sceneEntities"],
            json({"field:arena", "mav1:mav1", "landing_platform:landing_platform"}));
  EXPECT_EQ(r.json["images"], 152);
  EXPECT_EQ(r.json["jpeg"], 152) << "every image is a whole JPEG";
  ASSERT_FALSE(r.json["logMessages"].empty());
  EXPECT_EQ(r.json["logMessages"][0], "mav1/mission: state take_off") << r.json["logMessages"];
}

TEST_F(RigRecording, TwoLockstepRunsWithTheSameSeedWriteIdenticalBytes) {
  const auto a = read_file_bytes(runs_[0] / "run.mcap");
  const auto b = read_file_bytes(runs_[1] / "run.mcap");
  EXPECT_GT(a.size(), 100'000u);
  EXPECT_TRUE(a == b) << first_difference(a, b);
}

// The radio relay's datagrams (GNSS corrections) reach the autonomy between its
// control steps; two runs at once on two cores compete for time, so how far each
// autonomy has read differs. The recordings must not.
TEST(RigRecordingRadio, TwoConcurrentLockstepRunsWithTheBaseStationWriteIdenticalBytes) {
  const fs::path scenario = kSource / "tests/rig_app/data/c1_landing_basestation_short.yaml";
  std::array<fs::path, 2> out;
  std::vector<std::unique_ptr<ChildProcess>> rigs;
  for (int i = 0; i < 2; ++i) {
    out[i] = fresh_dir(i == 0 ? "radio-a" : "radio-b");
    auto argv = rig_argv(out[i]);
    argv[2] = scenario.string();
    rigs.push_back(std::make_unique<ChildProcess>(rig::supervisor::ChildSpec{
        .name = "rig", .argv = argv, .log_path = out[i].string() + ".log"}));
  }
  for (int i = 0; i < 2; ++i) {
    const auto status = rigs[i]->wait_for(180s);
    ASSERT_TRUE(status) << read_text(out[i].string() + ".log");
    ASSERT_EQ(status->code, 1) << "a timeout is exit code 1; "
                               << read_text(out[i].string() + ".log");
  }
  const auto a = read_file_bytes(out[0] / "run.mcap");
  const auto b = read_file_bytes(out[1] / "run.mcap");
  EXPECT_GT(a.size(), 100'000u);
  EXPECT_TRUE(a == b) << first_difference(a, b);
  const auto result = json::parse(read_text(out[0] / "result.json"));
  int corrections = 0;
  for (const auto& link : result["radio"]["links"])
    if (link["from"] == "basestation") corrections += link["delivered"].get<int>();
  EXPECT_GT(corrections, 10) << "corrections crossed the radio; " << result.dump();
  if (!HasFailure()) {
    for (const auto& o : out) {
      fs::remove_all(o);
      fs::remove(o.string() + ".log");
    }
  }
}

TEST(RigRecordingKilled, ARunKilledMidWayLeavesAReadableFileMissingAtMostTheLastSecond) {
  const fs::path out = fresh_dir("killed");
  // Paced at four times real time (lockstep finishes 15 s in well under a second),
  // so the test can kill it mid-way; killed once the file has four chunks (4 s).
  auto argv = rig_argv(out);
  argv.insert(argv.end(), {"--clock", "scaled:4"});
  ChildProcess rig({.name = "rig", .argv = argv, .log_path = out.string() + ".log"});
  const fs::path file = out / "run.mcap";
  McapReadResult before;
  for (int i = 0; i < 2400; ++i) {
    std::this_thread::sleep_for(25ms);
    if (!fs::exists(file)) continue;
    before = rig::record::read_mcap_stream(read_file_bytes(file));
    if (before.chunk_count >= 4) break;
  }
  ASSERT_GE(before.chunk_count, 4u) << read_text(out.string() + ".log");
  ASSERT_EQ(::kill(rig.pid(), SIGKILL), 0);
  const auto status = rig.wait_for(10s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->signal, SIGKILL);
  // The autonomy notices its rig is gone (its ports hang up); give it a moment.
  std::this_thread::sleep_for(500ms);

  const auto r = rig::record::read_mcap_stream(read_file_bytes(file));
  EXPECT_FALSE(r.complete);
  EXPECT_EQ(r.channels.size(), 15u) << "every channel is declared (9 of the rig, 6 Foxglove)";
  ASSERT_GE(r.chunk_count, before.chunk_count);
  // The last truth message on file, and the gap-free sequence up to it.
  std::uint64_t last_truth_ns = 0;
  std::uint32_t truth_messages = 0;
  for (const auto& m : r.messages) {
    if (r.channels.at(m.channel_id).topic != "/truth/mav1") continue;
    EXPECT_EQ(m.sequence, truth_messages++);
    last_truth_ns = m.log_time_ns;
  }
  EXPECT_EQ(truth_messages, last_truth_ns / 20'000'000) << "50 Hz from t = 20 ms, no gaps";
  EXPECT_GE(last_truth_ns, before.chunk_count * 1'000'000'000ull - 20'000'000ull)
      << "each complete chunk holds one second";

  const auto reader = rig::record::testing::install_node_reader();
  ASSERT_FALSE(HasFailure());
  const auto core = rig::record::testing::run_node_reader(reader, {"stream", file.string()});
  ASSERT_EQ(core.exit_code, 0) << core.json.dump();
  EXPECT_FALSE(core.json["done"]);
  EXPECT_EQ(core.json["countsByTopic"]["/truth/mav1"], truth_messages);
  if (!HasFailure()) {
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
  }
}

}  // namespace
