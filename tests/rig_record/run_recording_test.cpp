// RunRecording without a running rig: the channels every run declares, the
// payloads of the FC broadcast, movement, downlink, mission-event and fault
// channels against their schemas, the downlink's hold (the file does not
// depend on when datagrams were read), finish(), and JsonText's number and
// string forms. A real `rig run` is tested in tests/rig_app/rig_recording_test.cpp.
#include "rig/record/run_recording.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "json_schema_check.hpp"
#include "rig/record/json_text.hpp"
#include "rig/record/mcap_reader.hpp"
#include "rig/record/run_recording_schemas.hpp"
#include "test_files.hpp"

namespace rig::record {
namespace {

namespace dji = firmware_bridge::dji;
namespace telemetry = firmware_bridge::telemetry;
using nlohmann::json;

constexpr std::int64_t kMs = 1'000'000;

RunRecordingOptions options() {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  EXPECT_NE(source, nullptr) << "ctest sets HILRIG_SOURCE_DIR";
  return load_run_recording_options(std::filesystem::path(source ? source : ".") / "models");
}

// Every message of `r` conforms to its channel's schema.
void expect_messages_match_schemas(const McapReadResult& r) {
  for (const auto& m : r.messages) {
    const auto& channel = r.channels.at(m.channel_id);
    const auto problems = testing::schema_problems(r.schemas.at(channel.schema_id).data, m.data);
    for (const auto& p : problems) ADD_FAILURE() << channel.topic << ": " << p << "\n" << m.data;
  }
}

std::vector<json> payloads(const McapReadResult& r, const std::string& topic) {
  std::vector<json> out;
  for (const auto& m : r.messages) {
    if (r.channels.at(m.channel_id).topic == topic) out.push_back(json::parse(m.data));
  }
  return out;
}

TEST(JsonText, ShortestNumbersEscapedStringsAndNullForNonFinite) {
  JsonText j;
  j.begin_object()
      .field("f", 0.1f)
      .field("d", 0.1)
      .field("third", 1.0 / 3.0)
      .field("i", -3)
      .field("u", std::uint64_t{18446744073709551615ULL})
      .field("nan", std::nan(""))
      .field("inf", INFINITY)
      .field("s", "a\"b\\c\n\x01")
      .field("b", true)
      .key("a")
      .begin_array()
      .value(1)
      .begin_object()
      .end_object()
      .begin_array()
      .end_array()
      .end_array()
      .end_object();
  EXPECT_EQ(j.str(),
            R"({"f":0.1,"d":0.1,"third":0.3333333333333333,"i":-3,"u":18446744073709551615,)"
            R"("nan":null,"inf":null,"s":"a\"b\\c\n\u0001","b":true,"a":[1,{},[]]})");
  const auto back = json::parse(j.str());
  EXPECT_EQ(back["third"].get<double>(), 1.0 / 3.0) << "round trip";
  EXPECT_EQ(back["f"].get<float>(), 0.1f);
  j.clear();
  j.begin_array().value("x").end_array();
  EXPECT_EQ(j.str(), R"(["x"])");
}

TEST(RunRecordingOptions, FromTheModels) {
  const auto o = options();
  EXPECT_EQ(o.truth_period_ns, 20'000'000u);
  EXPECT_EQ(o.counters_period_ns, 1'000'000'000u);
  EXPECT_EQ(o.downlink_hold_ns, 100'000'000u);
  EXPECT_EQ(o.recorder.chunk_duration_ns, 1'000'000'000u);
}

TEST(RunRecording, DeclaresEveryChannelWithItsSchemaUpFront) {
  const auto file = testing::scratch_dir() / "run.mcap";
  {
    RunRecording rec(file, options(), {"mav1", "mav2"}, true);
    // A killed run keeps the declarations: they are on disk before any message.
    const auto early = read_mcap_stream(read_file_bytes(file));
    EXPECT_EQ(early.channels.size(), 21u);
    rec.finish(0);
  }
  const auto r = read_mcap_indexed(read_file_bytes(file));
  ASSERT_TRUE(r.complete) << (r.errors.empty() ? "" : r.errors.front());
  std::vector<std::string> topics;
  for (const auto& [id, c] : r.channels) {
    topics.push_back(c.topic);
    EXPECT_EQ(c.message_encoding, "json");
    const auto& schema = r.schemas.at(c.schema_id);
    EXPECT_EQ(schema.encoding, "jsonschema");
    const auto s = json::parse(schema.data);
    EXPECT_EQ(s["title"], schema.name);
    EXPECT_EQ(s["type"], "object");
  }
  EXPECT_EQ(
      topics,
      (std::vector<std::string>{
          "/truth/mav1", "/truth/mav2", "/truth/landing_platform", "/fc/mav1/broadcast",
          "/fc/mav2/broadcast", "/fc/mav1/movement", "/fc/mav2/movement", "/devices/mav1/fc",
          "/devices/mav1/feet", "/devices/mav2/fc", "/devices/mav2/feet", "/mission/mav1/downlink",
          "/mission/mav2/downlink", "/mission/mav1/events", "/mission/mav2/events", "/faults",
          // Foxglove's schemas after the rig's own (rig/record/foxglove_view.hpp)
          "/tf", "/scene", "/log", "/paths/mav1", "/paths/mav2"}));
  EXPECT_EQ(r.schemas.size(), 12u) << "the device channels share one schema, the paths another";
}

dji::FlightData full_broadcast() {
  dji::FlightData d;
  d.flag = dji::kAllBroadcastItems;
  d.time = {400, 12, 0};
  d.q_ground_body = {0.5f, 0.5f, -0.5f, 0.5f};
  d.acceleration = {0.1f, -0.2f, 9.81f};
  d.velocity = {{1.5f, -2.25f, 0.125f}, true, 3};
  d.angular_rate_rad_s = {0.01f, 0.02f, 0.03f};
  d.position = {0.42681, 0.94907, 12.5f, 8.0f, 5};
  d.magnetometer = {-100, 200, -300};
  d.rc = {0, 10, -10, 10000, 8000, -4545};
  d.gimbal = {1.0f, -2.0f, 3.0f, 7};
  d.flight_status = 3;
  d.battery_pct = 97;
  d.control_device = {0x4A, 2, true, false};
  return d;
}

TEST(RunRecording, BroadcastAndMovementPayloadsFollowTheirSchemas) {
  const auto file = testing::scratch_dir() / "run.mcap";
  {
    RunRecording rec(file, options(), {"mav1"}, false);
    const auto observer = rec.fc_observer("mav1");
    observer.broadcast(full_broadcast(), 10 * kMs);
    dji::FlightData partial;
    partial.flag = dji::item_bit(dji::BroadcastItem::time) | dji::item_bit(dji::BroadcastItem::rc);
    partial.time.ticks = 8;
    observer.broadcast(partial, 20 * kMs);
    const dji::MovementMode mode{dji::HorizontalMode::angle_deg, dji::VerticalMode::velocity_m_s,
                                 dji::YawMode::rate_deg_s, dji::HorizontalFrame::body, false};
    observer.movement(dji::MovementControl{mode, 0.1f, -40.0f, 0.5f, 36.0f}, true, 20 * kMs);
    rec.fc_broadcast("mav9", partial, 30 * kMs);  // not a vehicle of the run: ignored
    rec.finish(40 * kMs);
  }
  const auto r = read_mcap_indexed(read_file_bytes(file));
  ASSERT_TRUE(r.complete);
  expect_messages_match_schemas(r);
  const auto b = payloads(r, "/fc/mav1/broadcast");
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0]["flag"], 0x0FFF);
  EXPECT_EQ(b[0]["time"]["ticks"], 400);
  EXPECT_EQ(b[0]["quaternion"]["z"], 0.5);
  EXPECT_EQ(b[0]["velocity"]["y"], -2.25);
  EXPECT_EQ(b[0]["velocity"]["sensor_id"], 3);
  EXPECT_EQ(b[0]["position"]["latitude_rad"], 0.42681);
  EXPECT_EQ(b[0]["magnetometer"]["z"], -300);
  EXPECT_EQ(b[0]["rc"]["gear"], -4545);
  EXPECT_EQ(b[0]["gimbal"]["limit_bits"], 7);
  EXPECT_EQ(b[0]["flight_status"], 3);
  EXPECT_EQ(b[0]["battery_pct"], 97);
  EXPECT_EQ(b[0]["control_device"]["control_mode"], 0x4A);
  EXPECT_EQ(b[0]["control_device"]["onboard_authority"], true);
  EXPECT_EQ(b[1].size(), 3u) << "flag and the two items present only: " << b[1].dump();
  EXPECT_TRUE(b[1].contains("rc"));
  const auto m = payloads(r, "/fc/mav1/movement");
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], json::parse(R"({"mode_byte":10,"horizontal":"angle_deg","vertical":"velocity_m_s",
    "yaw_mode":"rate_deg_s","frame":"body","stable":false,"x":0.1,"y":-40,"z":0.5,"yaw":36,
    "clamped":true})"));
  EXPECT_EQ(r.messages.size(), 3u);
  EXPECT_EQ(r.messages[0].log_time_ns, 10u * kMs);
  EXPECT_EQ(r.messages[0].publish_time_ns, 10u * kMs);
}

telemetry::DownlinkMessage downlink(std::uint64_t seq, double t_s, const std::string& state,
                                    std::vector<std::string> events = {},
                                    const std::string& vehicle = "mav1") {
  telemetry::DownlinkMessage m;
  m.vehicle = vehicle;
  m.seq = seq;
  m.t_fc_s = t_s;
  m.mission_state = state;
  m.p_world_m = {1, 2, 3};
  m.events = std::move(events);
  return m;
}

// Feeds a run's downlink arriving in `order` (indexes into the messages, each
// read in the rig period `read_at_ms`) and returns the file's bytes.
std::vector<std::uint8_t> downlink_run(const std::filesystem::path& file,
                                       const std::vector<std::pair<int, int>>& read_at_ms) {
  const std::vector<telemetry::DownlinkMessage> sent = {
      downlink(0, 0.01, "takeoff"),
      downlink(0, 0.03, "wait", {}, "mav2"),
      downlink(1, 0.21, "takeoff"),
      downlink(2, 0.41, "search", {"reached_search_height"}),
      downlink(3, 0.45, "search", {"first_detection", "locked"}),
      downlink(4, 0.95, "approach"),  // younger than the hold when the run ends at 1 s
  };
  std::filesystem::create_directories(file.parent_path());
  RunRecording rec(file, options(), {"mav1", "mav2"}, false);
  for (int t_ms = 20; t_ms <= 1000; t_ms += 20) {
    for (const auto& [index, at_ms] : read_at_ms) {
      if (at_ms == t_ms) rec.downlink(sent[static_cast<std::size_t>(index)]);
    }
    rec.advance_to(t_ms * kMs);
  }
  rec.downlink(downlink(0, 0.5, "search", {}, "mav7"));
  rec.finish(1000 * kMs);
  const auto summary = json::parse(rec.summary_json());
  EXPECT_EQ(summary["downlink_dropped_at_end"], 1);
  EXPECT_EQ(summary["downlink_unknown_vehicle"], 1);
  EXPECT_EQ(summary["complete"], true);
  EXPECT_EQ(summary["messages"]["/mission/mav1/downlink"], 4);
  EXPECT_EQ(summary["messages"]["/mission/mav1/events"], 5);
  EXPECT_EQ(summary["file"], "run.mcap");
  return read_file_bytes(file);
}

TEST(RunRecording, DownlinkIsHeldSoTheFileDoesNotDependOnWhenItWasRead) {
  const auto dir = testing::scratch_dir();
  // Each message read in the period after it was sent, or a period later, in any order.
  const auto prompt = downlink_run(dir / "a" / "run.mcap",
                                   {{0, 20}, {1, 40}, {2, 220}, {3, 420}, {4, 460}, {5, 960}});
  const auto late = downlink_run(dir / "b" / "run.mcap",
                                 {{1, 60}, {0, 60}, {2, 240}, {4, 480}, {3, 480}, {5, 980}});
  EXPECT_TRUE(prompt == late) << "the hold orders what the socket delivered late";

  const auto r = read_mcap_indexed(prompt);
  ASSERT_TRUE(r.complete);
  expect_messages_match_schemas(r);
  const auto events = payloads(r, "/mission/mav1/events");
  ASSERT_EQ(events.size(), 5u);
  EXPECT_EQ(events[0], json::parse(R"({"kind":"state","name":"takeoff","previous":"",
    "downlink_seq":0})"));
  EXPECT_EQ(events[1]["name"], "search");
  EXPECT_EQ(events[1]["previous"], "takeoff");
  EXPECT_EQ(events[2], json::parse(R"({"kind":"event","name":"reached_search_height",
    "downlink_seq":2})"));
  EXPECT_EQ(events[4]["name"], "locked");
  const auto down = payloads(r, "/mission/mav1/downlink");
  ASSERT_EQ(down.size(), 4u);
  EXPECT_EQ(down[3]["events"], json({"first_detection", "locked"}));
  EXPECT_FALSE(down[0].contains("target"));
  // Logged at the flight-controller time of the sample, not when it was read.
  for (const auto& m : r.messages) {
    if (r.channels.at(m.channel_id).topic != "/mission/mav1/downlink") continue;
    EXPECT_EQ(static_cast<std::int64_t>(m.log_time_ns),
              std::llround(json::parse(m.data)["t_fc_s"].get<double>() * 1e9));
  }
}

TEST(RunRecording, FaultEventsAndNothingAfterFinish) {
  const auto file = testing::scratch_dir() / "run.mcap";
  RunRecording rec(file, options(), {"mav1"}, false);
  rec.fault_event(2000 * kMs, "mav1/lidar", "low_range", "begin");
  rec.advance_to(2000 * kMs);
  rec.fault_event(2500 * kMs, "mav1/lidar", "low_range", "end");
  rec.finish(3000 * kMs);
  EXPECT_FALSE(rec.recording());
  rec.fault_event(3100 * kMs, "mav1/lidar", "low_range", "begin");
  rec.fc_observer("mav1").broadcast(full_broadcast(), 3100 * kMs);
  rec.advance_to(3200 * kMs);
  rec.finish(3200 * kMs);
  const auto r = read_mcap_indexed(read_file_bytes(file));
  ASSERT_TRUE(r.complete);
  expect_messages_match_schemas(r);
  const auto f = payloads(r, "/faults");
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0], json::parse(R"({"device":"mav1/lidar","kind":"low_range","phase":"begin"})"));
  const auto log = payloads(r, "/log");
  ASSERT_EQ(log.size(), 2u) << "each fault event is a line in Foxglove's log too";
  EXPECT_EQ(log[0], json::parse(R"({"timestamp":{"sec":2,"nsec":0},"level":3,
    "message":"low_range on mav1/lidar: begin","name":"faults","file":"","line":0})"));
  EXPECT_EQ(log[1]["level"], 2) << "the end of a fault is INFO";
  EXPECT_EQ(r.messages.size(), 4u) << "calls after finish() are ignored";
  EXPECT_EQ(json::parse(rec.summary_json())["message_count"], 4);
}

}  // namespace
}  // namespace rig::record
