// `rig serve` with a picking MAV, checked from outside through the real
// CAN-over-UDP transport, as a bench driver would see it: the payload node's
// status at 100 Hz with the LIDAR reading the mount's height above the ground
// (geometry from the model files, the datasheet's error), a magnet command
// energising the gripper's magnet (status and the run's truth in result.json),
// and scheduled LIDAR and rod-switch faults on the wire.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/payload/can_conversion.hpp"
#include "firmware_bridge/payload/payload_codec.hpp"
#include "firmware_bridge/transport/can_bus.hpp"
#include "rig/supervisor/child_process.hpp"

namespace {

namespace fs = std::filesystem;
namespace pl = firmware_bridge::payload;
namespace transport = firmware_bridge::transport;
using firmware_bridge::params::ParameterNode;
using namespace std::chrono_literals;
using rig::supervisor::ChildProcess;
using Clock = std::chrono::steady_clock;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
const fs::path kBinary = HILRIG_TEST_BINARY_DIR;

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ParameterNode model(const std::string& relative) {
  return ParameterNode::load_file(kSource / "models" / relative);
}

// Truth from the model files: the LIDAR's beam origin above the ground when the
// Matrice 100 stands on its feet, and what the LIDAR-Lite v3 reads there on average.
struct LidarTruth {
  double range_m = 0;       //!< mount height above the ground [m]
  double expected_m = 0;    //!< range + the datasheet's nonlinearity below 1 m [m]
  double systematic_m = 0;  //!< bound of the per-unit offset and ripple [m]
  double sigma_m = 0;       //!< white noise [m]
  int no_return_cm = 0;

  LidarTruth() {
    const auto feet = model("vehicles/matrice100.yaml").child("feet");
    const auto pads = feet.numbers("positions_body_m", 12);
    const auto pad_box = feet.numbers("pad_box_m", 3);
    const double body_height_m = -pads[2] + pad_box[2] / 2;
    const auto mount = model("vehicles/picking_payload.yaml").child("lidar").numbers("p_body_m", 3);
    range_m = body_height_m + mount[2];
    const auto lidar = model("sensors/lidar_lite_v3.yaml");
    const double x = 1.0 - range_m / lidar.number("nonlinear_range_m");
    expected_m = range_m + (x > 0 ? lidar.number("nonlinear_max_m") * x * x : 0.0);
    systematic_m =
        (lidar.number("mean_offset_fraction") + lidar.number("ripple_fraction")) * range_m;
    sigma_m = lidar.number("near_sigma_m");
    no_return_cm = static_cast<int>(lidar.number("no_return_distance_cm"));
  }
};

struct Seen {
  double wall_s;  //!< since the device map appeared [s]
  pl::Status status;
};

TEST(RigServePayload, PayloadNodeOnCanOverUdpCarriesLidarMagnetAndFaults) {
  const fs::path out = fs::temp_directory_path() / ("hilrig-payload-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  // The bench scenario with a LIDAR no-return and a rod switch stuck open at 4-5.5 s.
  const fs::path scenario = out / "bench.yaml";
  std::ofstream(scenario) << read_text(kSource / "models/scenarios/c3_picking_bench.yaml")
                          << "faults:\n"
                             "  - {device: mav1/lidar, kind: lidar_no_return, at_s: 4.0, "
                             "duration_s: 1.5}\n"
                             "  - {device: mav1/gripper, kind: rod_switch_stuck, at_s: 4.0, "
                             "duration_s: 1.5, state: open}\n";
  ChildProcess rig({.name = "rig serve",
                    .argv = {(kBinary / "bin/rig").string(), "serve", scenario.string(), "--out",
                             (out / "run").string(), "--camera-scale", "0.25"},
                    .log_path = out / "serve.log"});
  const fs::path map_file = out / "run/devices.json";
  for (int i = 0; i < 400 && !fs::exists(map_file); ++i) std::this_thread::sleep_for(25ms);
  ASSERT_TRUE(fs::exists(map_file)) << read_text(out / "serve.log");
  const auto t0 = Clock::now();
  const auto map = nlohmann::json::parse(read_text(map_file));
  ASSERT_TRUE(map["vehicles"][0].contains("payload_bus")) << map.dump(2);
  const std::string address = map["vehicles"][0]["payload_bus"];
  EXPECT_THAT(address, ::testing::StartsWith("udp:127.0.0.1:"));
  auto bus = transport::open_can_bus(address);

  const pl::PayloadIds ids{
      static_cast<std::uint32_t>(model("devices/payload_node.yaml").number("can_base_id"))};
  pl::Decoder decoder(ids);
  std::vector<Seen> seen;
  std::uint8_t command_seq = 0;
  auto since_s = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  auto next_command = Clock::now();
  // Magnet on at 10 Hz from 1.0 s to 2.5 s of wall time, then off (still at 10 Hz).
  while (since_s() < 7.0) {
    while (const auto frame = bus->receive()) {
      const auto f = pl::from_can_frame(*frame);
      if (!f) continue;
      const auto m = decoder.push(*f);
      if (m && std::holds_alternative<pl::Status>(*m))
        seen.push_back({since_s(), std::get<pl::Status>(*m)});
    }
    if (since_s() > 1.0 && Clock::now() >= next_command) {
      bus->send(pl::to_can_frame(pl::encode_magnet_command(ids, {command_seq++, since_s() < 2.5})));
      next_command += 100ms;
    }
    std::this_thread::sleep_for(1ms);
  }
  rig.request_stop();
  const auto stopped = rig.wait_for(10s);
  ASSERT_TRUE(stopped);
  EXPECT_EQ(stopped->code, 0) << stopped->describe() << read_text(out / "serve.log");
  ASSERT_GT(seen.size(), 100U) << read_text(out / "serve.log");

  // 100 Hz: on the node's clock each status 10 ms after the previous one (a physics
  // step, 1 ms, either way where the 10 ms grid falls between steps), none lost, 10 ms
  // on average; on the wall clock (rig serve runs in real time) 100 per second within 15 %.
  int off_grid = 0;
  for (std::size_t i = 1; i < seen.size(); ++i) {
    const int dt_ms =
        static_cast<std::uint16_t>(seen[i].status.node_time_ms - seen[i - 1].status.node_time_ms);
    EXPECT_NEAR(dt_ms, 10, 1) << i;
    if (dt_ms != 10) ++off_grid;
  }
  const double node_span_ms = static_cast<std::uint16_t>(seen.back().status.node_time_ms -
                                                         seen.front().status.node_time_ms);
  EXPECT_NEAR(node_span_ms / (seen.size() - 1), 10.0, 0.01);
  EXPECT_LT(off_grid, static_cast<int>(seen.size() / 20));
  EXPECT_EQ(decoder.counters().lost_status, 0U);
  const double wall_rate_hz = (seen.size() - 1) / (seen.back().wall_s - seen.front().wall_s);
  EXPECT_NEAR(wall_rate_hz, 100.0, 15.0);

  // The LIDAR against the geometry, outside the fault window (node time before 3.9 s).
  const LidarTruth truth;
  double sum_m = 0;
  int fresh = 0, closed = 0, before_fault = 0, window = 0;
  for (const auto& s : seen) {
    const double node_s = s.status.node_time_ms * 1e-3;
    if (node_s > 3.9) continue;
    ++before_fault;
    EXPECT_EQ(s.status.lidar_status, pl::LidarStatus::kOk) << node_s;
    if (s.status.rod_switch_closed) ++closed;  // standing: the rod rests on the ground
    if (node_s < 0.5) continue;
    ++window;
    if (!s.status.lidar_fresh) continue;
    ++fresh;
    const double d_m = s.status.lidar_distance_cm * 0.01;
    EXPECT_NEAR(d_m, truth.expected_m, truth.systematic_m + 5 * truth.sigma_m + 0.015) << node_s;
    sum_m += d_m;
  }
  ASSERT_GT(fresh, 50);
  const double mean_m = sum_m / fresh;
  EXPECT_NEAR(mean_m, truth.expected_m,
              truth.systematic_m + 4 * truth.sigma_m / std::sqrt(fresh) + 0.01);
  EXPECT_EQ(closed, before_fault);
  // 50 Hz sensor, 100 Hz status: about every other status carries a fresh sample.
  EXPECT_NEAR(static_cast<double>(fresh) / window, 0.5, 0.05);

  // The magnet: energised within 0.2 s of the first command, off after the off commands.
  std::optional<double> on_at, off_at;
  for (const auto& s : seen) {
    if (!on_at && s.status.magnet_on) on_at = s.wall_s;
    if (on_at && !off_at && !s.status.magnet_on) off_at = s.wall_s;
  }
  ASSERT_TRUE(on_at);
  ASSERT_TRUE(off_at);
  EXPECT_NEAR(*on_at, 1.0, 0.25);
  EXPECT_NEAR(*off_at, 2.5, 0.25);

  // The faults on the wire, by the node's (simulated) clock.
  int in_fault = 0, after_fault = 0;
  for (const auto& s : seen) {
    const double node_s = s.status.node_time_ms * 1e-3;
    if (node_s > 4.05 && node_s < 5.45) {
      ++in_fault;
      EXPECT_EQ(s.status.lidar_status, pl::LidarStatus::kNoReturn) << node_s;
      EXPECT_EQ(s.status.lidar_distance_cm, truth.no_return_cm) << node_s;
      EXPECT_FALSE(s.status.rod_switch_closed) << node_s;
    } else if (node_s > 5.6) {
      ++after_fault;
      EXPECT_EQ(s.status.lidar_status, pl::LidarStatus::kOk) << node_s;
      EXPECT_TRUE(s.status.rod_switch_closed) << node_s;
    }
  }
  EXPECT_GT(in_fault, 100);
  EXPECT_GT(after_fault, 50);

  // The run's truth: the gripper's magnet was on for as long as the status said.
  const auto result = nlohmann::json::parse(read_text(out / "run/result.json"));
  const auto& payload = result["vehicles"]["mav1"]["payload"];
  EXPECT_NEAR(payload["magnet_on_s"].get<double>(), *off_at - *on_at, 0.15) << payload.dump(2);
  EXPECT_FALSE(payload["magnet_on_at_end"].get<bool>());
  EXPECT_GE(payload["magnet_commands"].get<int>(), static_cast<int>(command_seq) - 3);
  EXPECT_EQ(payload["rejected"], 0);
  EXPECT_GE(payload["status_sent"].get<int>(), static_cast<int>(seen.size()));
  RecordProperty("lidar_mean_m", std::to_string(mean_m));
  RecordProperty("lidar_expected_m", std::to_string(truth.expected_m));
  RecordProperty("status_rate_wall_hz", std::to_string(wall_rate_hz));
  RecordProperty("status_off_10ms_grid", std::to_string(off_grid));
  RecordProperty("statuses_seen", std::to_string(seen.size()));
  fs::remove_all(out);
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// A lockstep `rig run` of the bench with the autonomy started: its configuration names
// the payload node's bus, it opens it, logs the node's status counters and keeps the
// magnet commanded off (no picking mission yet).
TEST(RigRunPayload, TheAutonomyOpensThePayloadNodeAndLogsItsStatus) {
  const fs::path out =
      fs::temp_directory_path() / ("hilrig-payload-run-" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::create_directories(out);
  std::string text = read_text(kSource / "models/scenarios/c3_picking_bench.yaml");
  text = replaced(text, "clock: realtime", "clock: lockstep");
  text = replaced(text, "{value: 3600,", "{value: 6,");
  text = replaced(text, "start_autonomy: false", "start_autonomy: true");
  text = replaced(text, "mission: landing", "mission: hover_test");
  const fs::path scenario = out / "bench_run.yaml";
  std::ofstream(scenario) << text;
  ChildProcess rig({.name = "rig run",
                    .argv = {(kBinary / "bin/rig").string(), "run", scenario.string(), "--out",
                             (out / "run").string(), "--camera-scale", "0.25"},
                    .log_path = out / "run.log"});
  const auto status = rig.wait_for(120s);
  ASSERT_TRUE(status) << read_text(out / "run.log");
  EXPECT_THAT(read_text(out / "run/mav1-autonomy.yaml"),
              ::testing::HasSubstr("payload_node: {bus: \"udp:127.0.0.1:"));
  const std::string log = read_text(out / "run/logs/autonomy-mav1.log");
  const auto at = log.rfind("payload node: status ");
  ASSERT_NE(at, std::string::npos) << log;
  unsigned long long received = 0, heartbeats = 0, lost = 0, bad = 0;
  ASSERT_EQ(std::sscanf(log.c_str() + at,
                        "payload node: status %llu, heartbeats %llu, lost status %llu, bad frames "
                        "%llu",
                        &received, &heartbeats, &lost, &bad),
            4)
      << log.substr(at, 200);
  // The last status as the autonomy saw it: magnet off (it commands off), the LIDAR
  // valid, and the rod switch as the geometry says: the extended rod's face is 0.31 m
  // below the pivot (0.08 m below the body), the LIDAR 0.07 m below the body, so the
  // rod touches the ground only with the LIDAR below about 0.32 m.
  const std::string line = log.substr(at, log.find('\n', at) - at);
  EXPECT_THAT(line, ::testing::HasSubstr("magnet off"));
  EXPECT_THAT(line, ::testing::HasSubstr("(status 0)"));
  const auto lidar_at = line.find("lidar ");
  ASSERT_NE(lidar_at, std::string::npos) << line;
  const int lidar_cm = std::atoi(line.c_str() + lidar_at + 6);
  if (lidar_cm > 45) {
    EXPECT_THAT(line, ::testing::HasSubstr("rod switch open"));
  } else if (lidar_cm < 28) {
    EXPECT_THAT(line, ::testing::HasSubstr("rod switch closed"));
  }
  RecordProperty("last_status_line", line);
  const auto result = nlohmann::json::parse(read_text(out / "run/result.json"));
  const auto& payload = result["vehicles"]["mav1"]["payload"];
  const auto sent = payload["status_sent"].get<unsigned long long>();
  // 100 Hz of simulated time; the world goes on while the autonomy stops (up to 3 s).
  const double sim_s = result["sim_time_s"].get<double>();
  EXPECT_GE(static_cast<double>(sent), 100.0 * sim_s - 2.0);
  EXPECT_LE(static_cast<double>(sent), 100.0 * (sim_s + 3.1));
  // All but the few sent before the autonomy joined the bus arrive, none is lost or bad.
  EXPECT_LE(received, sent);
  EXPECT_GE(received, sent * 8 / 10) << payload.dump(2);
  EXPECT_EQ(lost, 0U);
  EXPECT_EQ(bad, 0U);
  EXPECT_GT(payload["magnet_commands"].get<int>(), 0);  // the autonomy's 10 Hz "off"
  EXPECT_EQ(payload["magnet_on_s"].get<double>(), 0.0);
  RecordProperty("status_received_by_autonomy", std::to_string(received));
  RecordProperty("status_sent", std::to_string(sent));
  fs::remove_all(out);
}

}  // namespace
