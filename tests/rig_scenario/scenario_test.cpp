#include "rig/scenario/scenario.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace rig::scenario {
namespace {

using firmware_bridge::params::ParameterError;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kKey(64, 'a');

std::string good_text() {
  return "name: test\n"
         "arena: mbzirc2017\n"
         "seed: 7\n"
         "clock: scaled:2.5\n"
         "time_limit_s: 60\n"
         "landing_vehicle: {enabled: true, start_s_m: 12.5}\n"
         "wind: {steady_world_m_s: [3, 0, 0], gust_std_m_s: 1.5}\n"
         "vehicles:\n"
         "  - id: mav1\n"
         "    model: matrice100\n"
         "    role: landing\n"
         "    start_p_world_m: [-30, -20, 0]\n"
         "    flight_controller: {app_id: 1022384, app_key: " +
         kKey +
         ", rc_mode: f}\n"
         "    mission: search_point\n"
         "faults:\n"
         "  - {device: mav1/lidar, kind: lidar_sunlight, start_s: 10}\n";
}

fs::path write(const std::string& text) {
  static int n = 0;
  const auto path = fs::temp_directory_path() / ("hilrig-scenario-" + std::to_string(::getpid()) +
                                                 "-" + std::to_string(n++) + ".yaml");
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& text) {
  try {
    Scenario::load(write(text));
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "no error";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Scenario, LoadsEveryField) {
  const auto s = Scenario::load(write(good_text()));
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.clock.kind, clock::ClockKind::kScaled);
  EXPECT_DOUBLE_EQ(s.clock.scale, 2.5);
  EXPECT_EQ(s.clock.to_string(), "scaled:2.5");
  EXPECT_DOUBLE_EQ(s.time_limit_s, 60.0);
  EXPECT_TRUE(s.landing_vehicle.enabled);
  EXPECT_DOUBLE_EQ(*s.landing_vehicle.start_s_m, 12.5);
  EXPECT_DOUBLE_EQ(s.wind.steady_world_m_s.x(), 3.0);
  ASSERT_EQ(s.vehicles.size(), 1u);
  EXPECT_EQ(s.vehicles[0].id, "mav1");
  EXPECT_EQ(s.vehicles[0].flight_controller.app_id, 1022384u);
  EXPECT_EQ(s.vehicles[0].start_p_world_m.y(), -20.0);
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].kind, "lidar_sunlight");
}

TEST(Scenario, ErrorsNameFileLineAndKey) {
  std::string msg = error_of(replace(good_text(), "clock: scaled:2.5", "clock: fast"));
  EXPECT_THAT(msg, HasSubstr(":4: clock: expected lockstep, realtime or scaled:N"));
  msg = error_of(replace(good_text(), "app_key: " + kKey, "app_key: 1234"));
  EXPECT_THAT(
      msg, HasSubstr(":13: vehicles[0].flight_controller.app_key: expected 64 hexadecimal digits"));
  msg = error_of(replace(good_text(), "role: landing", "role: racing"));
  EXPECT_THAT(msg, HasSubstr("vehicles[0].role: expected one of landing, picking"));
  msg = error_of(
      replace(good_text(), "start_p_world_m: [-30, -20, 0]", "start_p_world_m: [-30, -20]"));
  EXPECT_THAT(msg, HasSubstr("a list of 3 numbers"));
  msg = error_of(replace(good_text(), "time_limit_s: 60", "time_limit_s: -1"));
  EXPECT_THAT(msg, HasSubstr("time_limit_s: expected a number in [1, 86400]"));
  msg = error_of(replace(good_text(), "seed: 7\n", ""));
  EXPECT_THAT(msg, HasSubstr("seed: missing"));
}

TEST(Scenario, LateThresholdDefaultsToAboutOneFrameAndIsChecked) {
  EXPECT_DOUBLE_EQ(Scenario::load(write(good_text())).late_threshold_s, 0.025);
  const auto with = replace(good_text(), "seed: 7\n", "seed: 7\nlate_threshold_s: 0.1\n");
  EXPECT_DOUBLE_EQ(Scenario::load(write(with)).late_threshold_s, 0.1);
  const auto bad = replace(good_text(), "seed: 7\n", "seed: 7\nlate_threshold_s: -0.1\n");
  EXPECT_THAT(error_of(bad), HasSubstr(":4: late_threshold_s: expected a number in [0, 10]"));
}

// The rig is never kinder than the aircraft unless asked to be.
TEST(Scenario, SensorsAreRealisticUnlessTheScenarioAsksForIdealOnes) {
  EXPECT_EQ(Scenario::load(write(good_text())).sensors, SensorMode::realistic);
  const auto ideal = replace(good_text(), "seed: 7\n", "seed: 7\nsensors: ideal\n");
  EXPECT_EQ(Scenario::load(write(ideal)).sensors, SensorMode::ideal);
  EXPECT_THAT(error_of(replace(good_text(), "seed: 7\n", "seed: 7\nsensors: noisy\n")),
              HasSubstr(":4: sensors: expected one of ideal, realistic"));
}

TEST(Scenario, DuplicateVehicleIdsAreRejected) {
  std::string text = good_text();
  const auto start = text.find("  - id: mav1");
  const auto end = text.find("faults:");
  text.insert(end, text.substr(start, end - start));
  EXPECT_THAT(error_of(text), HasSubstr("an id not used by another vehicle"));
}

TEST(Scenario, DisksAndThePayloadBusAreOptionalAndChecked) {
  const auto plain = Scenario::load(write(good_text()));
  EXPECT_TRUE(plain.disks.empty());
  EXPECT_TRUE(plain.vehicles[0].payload_bus.empty());
  const auto picking =
      replace(replace(good_text(), "seed: 7\n", "seed: 7\ndisks: treasure_hunt_disks\n"),
              "role: landing\n", "role: picking\n    payload_bus: socketcan:vcan0\n");
  const auto s = Scenario::load(write(picking));
  EXPECT_EQ(s.disks, "treasure_hunt_disks");
  EXPECT_EQ(s.vehicles[0].payload_bus, "socketcan:vcan0");
  EXPECT_THAT(error_of(replace(good_text(), "seed: 7\n", "seed: 7\ndisks: ../etc\n")),
              HasSubstr(":4: disks: expected the name of a disk file"));
  EXPECT_THAT(error_of(replace(good_text(), "role: landing\n",
                               "role: landing\n    payload_bus: socketcan:vcan0\n")),
              HasSubstr("payload_bus: expected no payload_bus: only a picking MAV has one"));
  EXPECT_THAT(
      error_of(replace(good_text(), "role: landing\n", "role: picking\n    payload_bus: can0\n")),
      HasSubstr("udp-hub:HOST:PORT or socketcan:IFNAME"));
}

TEST(Scenario, TreasureHuntArenaChoosesItsJudgeAndExcludesDisks) {
  const auto hunt =
      Scenario::load(write(replace(good_text(), "seed: 7\n", "seed: 7\ntreasure_hunt: c3_hunt\n")));
  EXPECT_EQ(hunt.treasure_hunt, "c3_hunt");
  EXPECT_EQ(hunt.judge, "treasure_hunt");  // the arena decides, not the landing vehicle
  EXPECT_EQ(Scenario::load(write(good_text())).judge, "landing");
  EXPECT_THAT(
      error_of(replace(good_text(), "seed: 7\n", "seed: 7\ndisks: d\ntreasure_hunt: c3_hunt\n")),
      HasSubstr("treasure_hunt: expected either disks or treasure_hunt, not both"));
  EXPECT_THAT(error_of(replace(good_text(), "seed: 7\n", "seed: 7\njudge: treasure_hunt\n")),
              HasSubstr("judge: expected a treasure_hunt: arena"));
  EXPECT_EQ(Scenario::load(
                write(replace(good_text(), "seed: 7\n", "seed: 7\nexpected_outcome: time_limit\n")))
                .expected_outcome,
            "time_limit");
}

}  // namespace
}  // namespace rig::scenario
