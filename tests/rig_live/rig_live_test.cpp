// `rig run --live` with real processes (rig and autonomy over ptys, in
// lockstep): the Foxglove WebSocket client of @foxglove/ws-protocol (the
// package Foxglove's own tools use, over `ws`; ws_client/, installed by
// scripts/setup) connects to the URL in RUN/live.json, subscribes to the
// truth, the transforms, the scene and both cameras, and every message it
// receives is byte for byte the message of the same channel and log time in
// run.mcap (read with rig::record::read_mcap_indexed). run.mcap of a run with a
// client attached is byte-identical to one without --live, and a client that
// subscribes to everything and then never reads costs the lockstep run
// nothing: no missed deadline, a whole run.mcap, messages dropped and counted.
//
//   ctest --test-dir build -R RigLive --output-on-failure
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "live_run_support.hpp"
#include "rig/live/live_server.hpp"
#include "rig/record/mcap_reader.hpp"
#include "rig/supervisor/child_process.hpp"
#include "ws_test_client.hpp"

namespace {

using namespace rig::live::testing;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using nlohmann::json;
using rig::record::read_file_bytes;
using rig::supervisor::ChildProcess;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
const fs::path kBinary = HILRIG_TEST_BINARY_DIR;
const fs::path kScenario = kSource / "tests/rig_app/data/c1_landing_short.yaml";
const fs::path kClientDir = kSource / "tests/rig_live/ws_client";

std::vector<std::string> rig_argv(const fs::path& out, bool live) {
  std::vector<std::string> extra = {"--record-cameras", "5"};
  if (live) extra.insert(extra.end(), {"--live", "127.0.0.1:0"});
  return quick_run_argv(kBinary / "bin/rig", kScenario, out, extra);
}

std::uint16_t port_of(const std::string& url) {
  return static_cast<std::uint16_t>(std::stoi(url.substr(url.rfind(':') + 1)));
}

std::string hex(const std::string& bytes) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (const unsigned char b : bytes) {
    out.push_back(digits[b >> 4]);
    out.push_back(digits[b & 15]);
  }
  return out;
}

// Run A: --live with the Foxglove client attached; run B: no --live. Once for all tests.
class RigLive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    live_ = fresh_dir("client");
    plain_ = fresh_dir("plain");
    {
      ChildProcess rig(
          {.name = "rig", .argv = rig_argv(live_, true), .log_path = live_.string() + ".log"});
      if (const auto url = wait_for_url(live_, rig)) {
        url_ = *url;
        ChildProcess client({.name = "live_client",
                             .argv = {"node", (kClientDir / "live_client.mjs").string(), *url,
                                      (live_.string() + ".messages.jsonl"), "/truth/mav1", "/tf",
                                      "/scene", "/cameras/mav1/*"},
                             .log_path = live_.string() + ".client.log"});
        live_status_ = rig.wait_for(120s);
        client_status_ = client.wait_for(20s);  // the rig closes the connection at the end
      }
    }
    ChildProcess rig(
        {.name = "rig", .argv = rig_argv(plain_, false), .log_path = plain_.string() + ".log"});
    plain_status_ = rig.wait_for(120s);
  }
  static void TearDownTestSuite() {
    if (!::testing::UnitTest::GetInstance()->Passed()) return;  // kept to look at
    for (const auto& d : {live_, plain_}) {
      fs::remove_all(d);
      for (const char* tail : {".log", ".client.log", ".messages.jsonl"})
        fs::remove(d.string() + tail);
    }
  }
  void SetUp() override {
    ASSERT_FALSE(url_.empty()) << "no RUN/live.json; " << read_text(live_.string() + ".log");
    ASSERT_TRUE(live_status_) << "rig run --live did not finish; "
                              << read_text(live_.string() + ".log");
    ASSERT_EQ(live_status_->code, 1)
        << "a timeout is exit code 1; " << read_text(live_.string() + ".log");
    ASSERT_TRUE(plain_status_ && plain_status_->code == 1) << read_text(plain_.string() + ".log");
  }
  static json result(const fs::path& run) { return json::parse(read_text(run / "result.json")); }

  static inline fs::path live_, plain_;
  static inline std::string url_;
  static inline std::optional<rig::supervisor::ExitStatus> live_status_, client_status_,
      plain_status_;
};

// One test for both runs: ctest runs each test in its own process, so a second
// test of this fixture would make both runs again.
TEST_F(RigLive, TheFoxgloveClientGetsTheRecordedBytesAndRunMcapIsTheSameAsWithoutLive) {
  ASSERT_TRUE(client_status_ && client_status_->ok())
      << "the client did not end after the rig closed its connection; "
      << read_text(live_.string() + ".client.log");
  const json summary = client_summary(live_.string() + ".client.log");
  ASSERT_TRUE(summary.contains("serverInfo")) << read_text(live_.string() + ".client.log");
  EXPECT_EQ(summary["serverInfo"]["capabilities"], json::array());
  EXPECT_EQ(summary["errors"], json::array());
  EXPECT_EQ(summary["statuses"], json::array()) << "the client's requests were all accepted";

  const auto file = rig::record::read_mcap_indexed(read_file_bytes(live_ / "run.mcap"));
  ASSERT_TRUE(file.complete && file.errors.empty());
  // Advertised: every channel of the recording, with its schema.
  ASSERT_EQ(summary["channels"].size(), file.channels.size());
  for (const auto& c : summary["channels"]) {
    const auto& recorded = file.channels.at(c["id"].get<std::uint16_t>());
    EXPECT_EQ(c["topic"], recorded.topic);
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    EXPECT_EQ(c["schemaName"], file.schemas.at(recorded.schema_id).name);
    EXPECT_EQ(c["schema"], file.schemas.at(recorded.schema_id).data);
  }
  // Received: each message is one recorded on its topic at its log time, in time order.
  std::map<std::pair<std::string, std::uint64_t>, std::vector<std::string>> recorded;
  for (const auto& m : file.messages)
    recorded[{file.channels.at(m.channel_id).topic, m.log_time_ns}].push_back(hex(m.data));
  std::map<std::string, int> received;
  std::map<std::string, std::uint64_t> last_t;
  std::istringstream lines(read_text(live_.string() + ".messages.jsonl"));
  int unmatched = 0;
  for (std::string line; std::getline(lines, line);) {
    const json m = json::parse(line);
    const std::string topic = m["topic"];
    const std::uint64_t t = std::stoull(m["t_ns"].get<std::string>());
    auto& candidates = recorded[{topic, t}];
    const auto it = std::find(candidates.begin(), candidates.end(), m["hex"].get<std::string>());
    if (it == candidates.end()) {
      if (++unmatched <= 3) ADD_FAILURE() << topic << " at " << t << " ns is not in run.mcap";
      continue;
    }
    candidates.erase(it);  // a message is received once
    EXPECT_GE(t, last_t[topic]) << topic;
    last_t[topic] = t;
    ++received[topic];
  }
  EXPECT_EQ(unmatched, 0);
  // The client connects while the autonomy starts: it misses at most the first seconds.
  EXPECT_GE(received["/truth/mav1"], 400) << "of 750 (50 Hz for 15 s)";
  EXPECT_GE(received["/tf"], 800) << "of 1500";
  EXPECT_EQ(received["/scene"], 1) << "latched: written at t = 0, sent on subscribing";
  EXPECT_GE(received["/cameras/mav1/bottom"], 40) << "of 76";
  EXPECT_GE(received["/cameras/mav1/front"], 40) << "of 76";
  int total = 0;
  for (const auto& [topic, n] : received) total += n;
  const auto live = result(live_)["live"];
  std::printf("client received %s; live %s\n", json(received).dump().c_str(), live.dump().c_str());
  EXPECT_EQ(live["url"], url_);
  EXPECT_EQ(live["clients"], 1);
  EXPECT_EQ(live["messages_sent"], total) << "what the rig sent, the client received";
  EXPECT_EQ(live["messages_dropped"], 0) << "a client that keeps up loses nothing";
  EXPECT_EQ(live["client_errors"], 0);
  EXPECT_GT(live["bytes_sent"].get<std::uint64_t>(), 0u);

  // The recording does not see the live view.
  EXPECT_EQ(result(live_)["missed_deadlines"], 0);
  const auto a = read_file_bytes(live_ / "run.mcap"), b = read_file_bytes(plain_ / "run.mcap");
  EXPECT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b) << "run.mcap differs with --live";
  EXPECT_FALSE(result(plain_).contains("live"));
  EXPECT_FALSE(fs::exists(plain_ / "live.json"));
}

// A client that does the handshake with the subprotocol, subscribes to every
// channel and never reads again (a small receive buffer, so the rig's socket
// fills at once): the lockstep run goes on as without it, and its recording is whole.
TEST(RigLiveStalled, AStalledClientLosesMessagesButNeverSlowsTheLockstepRun) {
  const fs::path run = fresh_dir("stalled");
  ChildProcess rig({.name = "rig", .argv = rig_argv(run, true), .log_path = run.string() + ".log"});
  const auto url = wait_for_url(run, rig);
  ASSERT_TRUE(url) << read_text(run.string() + ".log");
  {
    rig::live::testing::WsTestClient stalled(port_of(*url), "foxglove.websocket.v1",
                                             /*receive_buffer_bytes=*/4096);
    ASSERT_EQ(stalled.read_json()["op"], "serverInfo");
    const json advertise = stalled.read_json();
    json subscriptions = json::array();
    for (const auto& c : advertise["channels"])
      subscriptions.push_back({{"id", c["id"]}, {"channelId", c["id"]}});
    stalled.send_text(json{{"op", "subscribe"}, {"subscriptions", subscriptions}}.dump());
    const auto status = rig.wait_for(120s);  // reading nothing meanwhile
    ASSERT_TRUE(status && status->code == 1) << read_text(run.string() + ".log");
  }
  const auto r = json::parse(read_text(run / "result.json"));
  std::printf("stalled client: live %s\n", r["live"].dump().c_str());
  EXPECT_EQ(r["missed_deadlines"], 0);
  EXPECT_EQ(r["live"]["clients"], 1);
  // More than its queue holds: dropped while the run went on, not only left over at the end.
  const auto limits = rig::live::load_live_server_options(kSource / "models", {});
  EXPECT_GT(r["live"]["messages_dropped"].get<std::uint64_t>(), limits.queue_messages);
  EXPECT_EQ(r["live"]["client_errors"], 0);
  const auto file = rig::record::read_mcap_indexed(read_file_bytes(run / "run.mcap"));
  EXPECT_TRUE(file.complete && file.errors.empty());
  EXPECT_EQ(file.messages.size(), r["recording"]["message_count"]);
  if (!HasFailure()) {
    fs::remove_all(run);
    fs::remove(run.string() + ".log");
  }
}

// `rig serve --live`: the default address when none is given after the
// option is loopback; a client gets the truth in real time until the rig is stopped.
TEST(RigServeLive, PublishesUntilStoppedAndReportsItsClient) {
  const fs::path run = fresh_dir("serve");
  ChildProcess rig({.name = "rig",
                    .argv = {(kBinary / "bin/rig").string(), "serve", kScenario.string(), "--out",
                             run.string(), "--camera-scale", "0.25", "--live", "127.0.0.1:0"},
                    .log_path = run.string() + ".log"});
  const auto url = wait_for_url(run, rig);
  ASSERT_TRUE(url) << read_text(run.string() + ".log");
  EXPECT_EQ(url->rfind("ws://127.0.0.1:", 0), 0u) << *url;
  {
    rig::live::testing::WsTestClient client(port_of(*url), "foxglove.websocket.v1");
    const json info = client.read_json();
    ASSERT_EQ(info["op"], "serverInfo");
    // rig serve runs in real time: it offers rig.inject_fault, advertised before the channels.
    EXPECT_EQ(info["capabilities"], json::array({"services"}));
    const json services = client.read_json();
    ASSERT_EQ(services["op"], "advertiseServices");
    EXPECT_EQ(services["services"][0]["name"], "rig.inject_fault");
    // Channels may come in more than one advertise (those that appear once the run
    // has started): read until the truth channel is among them.
    std::optional<std::uint32_t> truth;
    for (int i = 0; i < 8 && !truth; ++i) {
      const json advertise = client.read_json();
      ASSERT_EQ(advertise["op"], "advertise");
      for (const auto& c : advertise["channels"])
        if (c["topic"] == "/truth/mav1") truth = c["id"].get<std::uint32_t>();
    }
    ASSERT_TRUE(truth);
    client.send_text(
        json{{"op", "subscribe"}, {"subscriptions", {{{"id", 9}, {"channelId", *truth}}}}}.dump());
    std::uint64_t last_t = 0;
    for (int i = 0; i < 25; ++i) {  // half a second of the 50 Hz truth
      const auto m = client.read();
      ASSERT_TRUE(m.binary);
      ASSERT_GT(m.bytes.size(), 13u);
      EXPECT_EQ(m.bytes[0], 0x01);
      std::uint64_t t = 0;
      for (int b = 7; b >= 0; --b) t = (t << 8) | static_cast<unsigned char>(m.bytes[5 + b]);
      EXPECT_GT(t, last_t);
      last_t = t;
      EXPECT_TRUE(json::parse(m.bytes.substr(13)).contains("p_world_m"));
    }
  }
  rig.request_stop();
  const auto status = rig.wait_for(20s);
  ASSERT_TRUE(status && status->exited && status->code == 0) << read_text(run.string() + ".log");
  const auto live = json::parse(read_text(run / "result.json"))["live"];
  EXPECT_EQ(live["clients"], 1);
  EXPECT_GE(live["messages_sent"].get<int>(), 25);
  EXPECT_EQ(live["client_errors"], 0);
  if (!HasFailure()) {
    fs::remove_all(run);
    fs::remove(run.string() + ".log");
  }
}

}  // namespace
