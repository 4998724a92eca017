// camera_disconnect on a real Unix socket, read by the FrameClient the autonomy
// uses: the rig's MAV (built by rig::app::ScenarioBuilder from a scenario, so
// the fault is bound as `rig run` binds it) streams its bottom camera in
// lockstep delivery; when the fault starts the reader sees the hang-up (EOF),
// while it lasts no exposure is made and no reader is accepted, and after it the
// reader, which retried meanwhile, gets the very first exposure of the camera's
// return with the sequence restarting at 0. A camera the MAV does not carry is
// refused with file and line where the schedule is bound.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "firmware_bridge/camera/frame_client.hpp"
#include "firmware_bridge/transport/uri.hpp"
#include "rig/app/scenario_builder.hpp"

namespace {

namespace fs = std::filesystem;
namespace fbc = firmware_bridge::camera;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;

// A landing MAV on the ground with one camera fault (lockstep: lockstep delivery).
std::string scenario_text(const std::string& fault) {
  return "name: camfault\narena: mbzirc2017\nseed: 3\nclock: lockstep\ntime_limit_s: 60\n"
         "sensors: ideal\nlanding_vehicle: {enabled: true}\nvehicles:\n"
         "  - id: mav1\n    model: matrice100\n    role: landing\n"
         "    start_p_world_m: [-35.0, -22.0, 0.0]\n"
         "    flight_controller: {app_id: 1, app_key: " +
         std::string(64, 'a') + "}\n    mission: landing\nfaults:\n" + fault;
}

// What the reader thread saw: each frame's sequence and exposure time, and when
// (in the rig's time) the hang-up reached it.
struct Seen {
  std::mutex m;
  std::vector<std::pair<std::uint32_t, std::uint64_t>> frames;  // (sequence, timestamp_us)
  std::uint64_t disconnects = 0;
  std::uint64_t connects = 0;
};

class CameraDisconnectTest : public ::testing::Test {
 protected:
  void SetUp() override {
    out_ = fs::temp_directory_path() / ("hilrig-camfault-" + std::to_string(::getpid()));
    fs::remove_all(out_);
    fs::create_directories(out_);
  }
  void TearDown() override { fs::remove_all(out_); }
  rig::scenario::Scenario scenario_of(const std::string& fault) {
    const fs::path file = out_ / "camfault.yaml";
    std::ofstream(file) << scenario_text(fault);
    return rig::scenario::Scenario::load(file);
  }
  fs::path out_;
};

TEST_F(CameraDisconnectTest, TheReaderSeesEofThenNothingThenTheFirstFrameOfTheReturn) {
  const auto scenario = scenario_of(
      "  - {device: mav1/cameras, kind: camera_disconnect, at_s: 0.5, duration_s: 0.5, camera: "
      "bottom}\n");
  rig::app::ScenarioBuilder builder(
      scenario, {.models_dir = kSource / "models", .out_dir = out_ / "run", .camera_scale = 0.25});
  auto world = builder.build_world();
  auto radio = builder.build_radio(world);
  rig::app::SceneCache scenes([&](double t) { return world.scene_at(t); });
  bool late = false;
  std::vector<std::unique_ptr<rig::app::Mav>> mavs;
  mavs.push_back(builder.build_mav(world, scenario.vehicles[0], scenes, late));
  auto injector = builder.build_faults(world, *radio, mavs);
  EXPECT_TRUE(injector->unbound().empty());
  auto& cameras = mavs[0]->devices.cameras->cameras();

  std::string uri;
  for (const auto& [name, stream] : cameras.streams()) {
    if (name == "bottom") uri = stream.substr(std::string("stream://").size());
  }
  ASSERT_FALSE(uri.empty());
  // The autonomy's reader, in its own thread as the autonomy is its own process.
  Seen seen;
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    fbc::FrameClientOptions options;
    options.reconnect_interval = 10ms;
    fbc::FrameClient client(firmware_bridge::transport::parse_device_uri(uri), options);
    while (!stop) {
      fbc::Frame f;
      const bool got = client.next(f, 5ms);
      std::lock_guard lock(seen.m);
      if (got) seen.frames.emplace_back(f.header.sequence, f.header.timestamp_us);
      seen.disconnects = client.stats().disconnects;
      seen.connects = client.stats().connects;
    }
  });

  // The run's order per 1 ms step: world, faults, cameras. While the camera is
  // gone the rig runs slower than the reader's retry interval, as with rendering.
  std::uint64_t disconnects_seen_at_us = 0;
  const std::vector<rig::faults::VehicleHeight> heights{{"mav1", 0.0}};
  for (std::int64_t step = 1; step <= 1500; ++step) {
    const rig::app::StepTime t{.t_ns = step * 1'000'000, .t_s = step * 1e-3};
    injector->step(t.t_s, heights);
    mavs[0]->devices.cameras->step(t);
    mavs[0]->devices.cameras->write_outputs(t.t_ns);
    if (t.t_s >= 0.5 && t.t_s < 1.0) std::this_thread::sleep_for(500us);
    std::lock_guard lock(seen.m);
    if (seen.disconnects > 0 && disconnects_seen_at_us == 0)
      disconnects_seen_at_us = static_cast<std::uint64_t>(step) * 1000;
  }
  std::this_thread::sleep_for(50ms);
  stop = true;
  reader.join();

  // EOF within the fault's first 0.1 s (the reader polls every 5 ms of wall time).
  EXPECT_EQ(seen.disconnects, 1u);
  EXPECT_GE(disconnects_seen_at_us, 500'000u);
  EXPECT_LT(disconnects_seen_at_us, 600'000u);
  EXPECT_EQ(seen.connects, 2u) << "the first connection and one reconnect, during the fault";
  // Every frame before the fault, none during it, every one after it.
  std::size_t before = 0, during = 0, after = 0;
  std::uint32_t first_after_sequence = 99;
  std::uint64_t first_after_us = 0;
  for (const auto& [sequence, stamp_us] : seen.frames) {
    if (stamp_us < 500'000) ++before;
    if (stamp_us >= 500'000 && stamp_us < 1'000'000) ++during;
    if (stamp_us >= 1'000'000 && after++ == 0) {
      first_after_sequence = sequence;
      first_after_us = stamp_us;
    }
  }
  EXPECT_GE(before, 18u);  // 40 Hz from the reader's first connection (t = 0.025 s or so)
  EXPECT_EQ(during, 0u);
  EXPECT_EQ(first_after_us, 1'000'000u) << "the first exposure of the return";
  EXPECT_EQ(first_after_sequence, 0u) << "re-enumerated";
  EXPECT_EQ(after, 21u);  // 1.000 ... 1.500 s at 40 Hz

  const auto counters = cameras.counters();
  ASSERT_EQ(counters.size(), 2u);
  for (const auto& c : counters) {
    if (c.name != "bottom") {
      EXPECT_EQ(c.disconnects, 0u) << c.name;
      EXPECT_EQ(c.frames_not_exposed_while_gone, 0u) << c.name;
      continue;
    }
    EXPECT_EQ(c.disconnects, 1u);
    EXPECT_EQ(c.frames_not_exposed_while_gone, 20u);  // 0.500 ... 0.975 s
    EXPECT_EQ(c.exposures, 61u - 20u);
    EXPECT_EQ(c.stream.readers_accepted, 2u);
    EXPECT_EQ(c.stream.lockstep_timeouts, 0u) << "the rig never waited for a gone camera";
  }
}

TEST_F(CameraDisconnectTest, ACameraTheMavDoesNotCarryIsRefusedWithFileAndLine) {
  const auto scenario = scenario_of(
      "  - device: mav1/cameras\n"
      "    kind: camera_disconnect\n"
      "    at_s: 1\n"
      "    camera: rear\n");
  rig::app::ScenarioBuilder builder(
      scenario, {.models_dir = kSource / "models", .out_dir = out_ / "run", .camera_scale = 0.25});
  auto world = builder.build_world();
  auto radio = builder.build_radio(world);
  rig::app::SceneCache scenes([&](double t) { return world.scene_at(t); });
  bool late = false;
  std::vector<std::unique_ptr<rig::app::Mav>> mavs;
  mavs.push_back(builder.build_mav(world, scenario.vehicles[0], scenes, late));
  try {
    builder.build_faults(world, *radio, mavs);
    FAIL() << "accepted a camera mav1 does not carry";
  } catch (const firmware_bridge::params::ParameterError& e) {
    EXPECT_THAT(e.what(), HasSubstr("camfault.yaml:19: faults[0].camera: expected a camera of "
                                    "mav1: bottom, front, got 'rear'"));
  }
}

}  // namespace
