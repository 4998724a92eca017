// The live view's page and rig.inject_fault with real processes.
//
// RigLivePage: a lockstep `rig run --live --live-wait` of the short landing
// scenario, and the page the rig serves (rig/live/web/) opened in Debian's
// headless Chromium through playwright-core (page_check/, installed by
// scripts/setup): the page connects, the MAV's marker moves as the truth
// says (compared with run.mcap's /truth/mav1 at the same simulated times), the
// list of mission states grows, no script error, and a screenshot is taken.
// A lockstep run offers no service.
//
// RigInjectFault: a real-time run; @foxglove/ws-protocol's client calls
// rig.inject_fault with a valid entry, a bad kind and a device the run does not
// have: the first is accepted and starts at the next step (result.json's fault
// events and the /log channel of run.mcap say so), the others are refused with
// the scenario loader's messages and counted.
//
//   ctest --test-dir build -R 'RigLivePage|RigInjectFault' --output-on-failure
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "live_run_support.hpp"
#include "rig/record/mcap_reader.hpp"

namespace {

using namespace rig::live::testing;
using rig::supervisor::ChildProcess;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
const fs::path kBinary = HILRIG_TEST_BINARY_DIR;
const fs::path kScenario = kSource / "tests/rig_app/data/c1_landing_short.yaml";

std::vector<std::string> rig_run(const fs::path& out, std::vector<std::string> extra) {
  extra.insert(extra.begin(), {"--live", "127.0.0.1:0"});
  return quick_run_argv(kBinary / "bin/rig", kScenario, out, extra);
}

// (t [s], x, y) of every /truth/mav1 message of run.mcap.
std::vector<std::array<double, 3>> truth_track(const fs::path& mcap) {
  std::vector<std::array<double, 3>> out;
  const auto recording = rig::record::read_mcap_indexed(rig::record::read_file_bytes(mcap));
  for (const auto& m : recording.messages) {
    if (recording.channels.at(m.channel_id).topic != "/truth/mav1") continue;
    const json j = json::parse(m.data);
    out.push_back({m.log_time_ns * 1e-9, j["p_world_m"]["x"], j["p_world_m"]["y"]});
  }
  return out;
}

TEST(RigLivePage, ShowsTheMavMovingAndTheMissionStatesInHeadlessChromium) {
  const fs::path run = fresh_dir("page");
  const fs::path screenshot = run.string() + ".png";
  ChildProcess rig({.name = "rig",
                    .argv = rig_run(run, {"--live-wait", "60"}),
                    .log_path = run.string() + ".log"});
  const auto url = wait_for_url(run, rig);
  ASSERT_TRUE(url) << read_text(run.string() + ".log");
  ChildProcess page(
      {.name = "page_check",
       .argv = {"node", (kSource / "tests/rig_live/page_check/page_check.mjs").string(), *url,
                screenshot.string()},
       .log_path = run.string() + ".page.log"});
  const auto rig_status = rig.wait_for(180s);
  const auto page_status = page.wait_for(60s);
  ASSERT_TRUE(rig_status) << read_text(run.string() + ".log");
  ASSERT_TRUE(page_status) << read_text(run.string() + ".page.log");
  const json summary = client_summary(run.string() + ".page.log");
  ASSERT_EQ(page_status->code, 0) << summary.dump();
  EXPECT_EQ(summary["title"], "hilrig live view");
  EXPECT_TRUE(summary["connected"]);
  EXPECT_EQ(summary["console_errors"], json::array()) << summary.dump();
  EXPECT_EQ(summary["page_errors"], json::array()) << summary.dump();
  EXPECT_EQ(summary["capabilities"], json::array()) << "a lockstep run offers no service";

  // The marker: where the page put mav1 is the truth at that simulated time.
  const auto truth = truth_track(run / "run.mcap");
  ASSERT_FALSE(truth.empty());
  std::vector<json> seen;
  for (const auto& s : summary["samples"])
    if (!s["mav"].is_null()) seen.push_back(s["mav"]);
  ASSERT_GE(seen.size(), 3u) << summary.dump();
  double moved_m = 0;
  for (const auto& mav : seen) {
    const double t = mav["t_s"];
    const auto at = std::min_element(truth.begin(), truth.end(), [t](const auto& a, const auto& b) {
      return std::abs(a[0] - t) < std::abs(b[0] - t);
    });
    ASSERT_LT(std::abs((*at)[0] - t), 0.011) << t;  // /tf is written with the truth
    EXPECT_NEAR(mav["x"].get<double>(), (*at)[1], 0.1) << t;
    EXPECT_NEAR(mav["y"].get<double>(), (*at)[2], 0.1) << t;
    moved_m =
        std::max(moved_m, std::hypot(mav["x"].get<double>() - seen.front()["x"].get<double>(),
                                     mav["y"].get<double>() - seen.front()["y"].get<double>()));
  }
  EXPECT_GT(moved_m, 2.0) << "the MAV climbs towards the search point in these 15 s";
  // The list of mission states grows while the page watches.
  const auto& samples = summary["samples"];
  EXPECT_GT(samples.back()["events"].get<int>(), samples.front()["events"].get<int>());
  EXPECT_GE(summary["events"].size(), 2u) << summary.dump();
  // A PNG of the page.
  const std::string png = read_text(screenshot);
  ASSERT_GT(png.size(), 10000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const json result = json::parse(read_text(run / "result.json"));
  EXPECT_GE(result["live"]["pages_served"].get<int>(), 2);  // index.html, view.js
  EXPECT_EQ(result["live"]["client_errors"], 0);
  if (!::testing::Test::HasFailure()) fs::remove_all(run);
}

TEST(RigInjectFault, AcceptsAValidEntryAndRefusesBadOnesWithTheScenarioMessages) {
  const fs::path run = fresh_dir("inject");
  ChildProcess rig({.name = "rig",
                    .argv = rig_run(run, {"--clock", "realtime"}),
                    .log_path = run.string() + ".log"});
  const auto url = wait_for_url(run, rig);
  ASSERT_TRUE(url) << read_text(run.string() + ".log");
  std::this_thread::sleep_for(3s);  // into the run
  const std::string valid =
      R"({"device":"mav1/fc","kind":"serial_latency","duration_s":2,"latency_s":0.02})";
  ChildProcess client(
      {.name = "inject_client",
       .argv = {"node", (kSource / "tests/rig_live/ws_client/inject_client.mjs").string(), *url,
                valid, R"({"device":"mav1/fc","kind":"serial_meltdown"})",
                R"({"device":"mav1/lidar","kind":"lidar_no_return","duration_s":1})"},
       .log_path = run.string() + ".client.log"});
  const auto client_status = client.wait_for(30s);
  const auto rig_status = rig.wait_for(60s);
  ASSERT_TRUE(rig_status) << read_text(run.string() + ".log");
  ASSERT_TRUE(client_status && client_status->code == 0) << read_text(run.string() + ".client.log");
  const json summary = client_summary(run.string() + ".client.log");
  EXPECT_EQ(summary["serverInfo"]["capabilities"], json::array({"services"}));
  const auto& calls = summary["calls"];
  ASSERT_EQ(calls.size(), 3u) << summary.dump();
  ASSERT_TRUE(calls[0].contains("response")) << calls[0].dump();
  const json accepted = calls[0]["response"];
  EXPECT_EQ(accepted["kind"], "serial_latency");
  EXPECT_EQ(accepted["device"], "mav1/fc");
  const double requested_s = accepted["requested_at_s"];
  EXPECT_GT(requested_s, 1.0);
  EXPECT_NE(calls[1]["failure"].get<std::string>().find("serial_meltdown"), std::string::npos)
      << calls[1].dump();
  EXPECT_NE(calls[2]["failure"].get<std::string>().find("not emulated"), std::string::npos)
      << calls[2].dump();

  // The run did it: started at the step after the request, ended 2 s later.
  const json result = json::parse(read_text(run / "result.json"));
  std::vector<json> events;
  for (const auto& e : result["fault_events"])
    if (e["kind"] == "serial_latency") events.push_back(e);
  ASSERT_EQ(events.size(), 2u) << result["fault_events"].dump();
  EXPECT_NEAR(events[0]["t_s"].get<double>(), requested_s, 0.01);
  EXPECT_NEAR(events[1]["t_s"].get<double>() - events[0]["t_s"].get<double>(), 2.0, 0.01);
  EXPECT_EQ(result["live"]["service_calls"], 3);
  EXPECT_EQ(result["live"]["service_failures"], 2);
  ASSERT_EQ(result["live"]["injected_faults"].size(), 1u);
  EXPECT_EQ(result["live"]["injected_faults"][0]["request"], valid);
  // And the recording's log shows it to a viewer.
  const auto recording =
      rig::record::read_mcap_indexed(rig::record::read_file_bytes(run / "run.mcap"));
  int log_lines = 0;
  for (const auto& m : recording.messages) {
    if (recording.channels.at(m.channel_id).topic != "/log") continue;
    if (std::string(m.data.begin(), m.data.end()).find("serial_latency") != std::string::npos)
      ++log_lines;
  }
  EXPECT_EQ(log_lines, 2);
  if (!::testing::Test::HasFailure()) fs::remove_all(run);
}

}  // namespace
