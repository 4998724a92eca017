// The fault schedule: every kind loads with its parameters, mistakes are
// rejected at load time with file, line and what was expected (the list of
// valid kinds for an unknown one), and starts by time or condition, ends by
// duration, with events through the callback and in the history.
#include "rig/faults/fault_schedule.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

namespace rig::faults {
namespace {

using firmware_bridge::params::ParameterError;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string scenario_text(const std::string& faults, const std::string& sensors = "realistic") {
  return "name: test\n"
         "arena: mbzirc2017\n"
         "seed: 7\n"
         "time_limit_s: 60\n"
         "sensors: " +
         sensors +
         "\n"
         "vehicles:\n"
         "  - id: mav1\n"
         "    model: matrice100\n"
         "    role: landing\n"
         "    start_p_world_m: [0, 0, 0]\n"
         "    flight_controller: {app_id: 1, app_key: " +
         std::string(64, 'a') +
         "}\n"
         "    mission: landing\n"
         "faults:\n" +
         faults;
}

fs::path write(const std::string& text) {
  static int n = 0;
  const auto path = fs::temp_directory_path() / ("hilrig-faults-" + std::to_string(::getpid()) +
                                                 "-" + std::to_string(n++) + ".yaml");
  std::ofstream(path) << text;
  return path;
}

FaultSchedule load(const std::string& faults, const std::string& sensors = "realistic") {
  return FaultSchedule::load(scenario::Scenario::load(write(scenario_text(faults, sensors))));
}

std::string error_of(const std::string& faults, const std::string& sensors = "realistic") {
  try {
    load(faults, sensors);
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "no error";
}

TEST(FaultSchedule, EveryKindLoadsWithItsParameters) {
  const auto s = load(
      "  - {device: world/gnss_atmosphere, kind: gnss_drift_scale, at_s: 1, scale: 2.5}\n"
      "  - {device: mav1/gnss, kind: gnss_jump, at_s: 2, duration_s: 3, offset_ned_m: [5, -4, 0]}\n"
      "  - {device: mav1/gnss, kind: gnss_outage, at_s: 3, duration_s: 10}\n"
      "  - {device: mav1/baro, kind: baro_drift_ramp, at_s: 0, rate_m_s: 0.05}\n"
      "  - {device: mav1/lidar, kind: lidar_sunlight, when: {height_above_m: 6}}\n"
      "  - {device: mav1/lidar, kind: lidar_no_return, at_s: 4}\n"
      "  - {device: mav1/feet, kind: foot_switch_stuck, at_s: 1, switches: [0, 5], state: closed}\n"
      "  - {device: mav1/gripper, kind: rod_switch_stuck, at_s: 1, state: open}\n"
      "  - {device: mav1/feet, kind: weak_magnet, at_s: 1, force_scale: 0.3}\n"
      "  - {device: mav1/fc, kind: serial_byte_loss, at_s: 1, probability: 0.1}\n"
      "  - {device: mav1/fc, kind: serial_corruption, at_s: 1, probability: 0.01, direction: "
      "to_driver}\n"
      "  - {device: mav1/feet, kind: serial_latency, at_s: 1, latency_s: 0.05, direction: "
      "from_driver}\n"
      "  - {device: mav1/feet, kind: serial_disconnect, at_s: 1, duration_s: 2}\n"
      "  - {device: mav1/payload, kind: can_bus_off, at_s: 1, duration_s: 2}\n"
      "  - {device: mav1/fc, kind: compass_failsafe, at_s: 0.5}\n"
      "  - {device: mav1/motors, kind: motor_failure, at_s: 1, rotor: 2, thrust_scale: 0}\n"
      "  - {device: world/wind, kind: wind_gust, when: {height_above_m: 3, vehicle: mav1}, "
      "duration_s: 5, gust_world_m_s: [6, 0, 0], rise_time_s: 1.5}\n"
      "  - {device: mav1/radio, kind: radio_loss, at_s: 1, probability: 0.2}\n"
      "  - {device: world/radio, kind: radio_latency, at_s: 1, latency_s: 0.3}\n"
      "  - {device: world/basestation_radio, kind: radio_partition, at_s: 2, duration_s: 5}\n"
      "  - {device: mav1/cameras, kind: camera_disconnect, at_s: 3, duration_s: 3, camera: "
      "bottom}\n");
  ASSERT_EQ(s.faults().size(), fault_kinds().size());
  for (std::size_t i = 0; i < fault_kinds().size(); ++i) {
    EXPECT_EQ(s.faults()[i].kind, fault_kinds()[i].kind) << i;
  }
  const auto& f = s.faults();
  EXPECT_DOUBLE_EQ(f[0].parameters.scale, 2.5);
  EXPECT_EQ(f[0].vehicle, "");
  EXPECT_EQ(f[1].vehicle, "mav1");
  EXPECT_EQ(f[1].device_name, "gnss");
  EXPECT_EQ(f[1].parameters.offset_ned_m, Eigen::Vector3d(5, -4, 0));
  EXPECT_DOUBLE_EQ(*f[1].duration_s, 3.0);
  EXPECT_FALSE(f[3].duration_s);  // to the end
  EXPECT_DOUBLE_EQ(*f[4].start.height_above_m, 6.0);
  EXPECT_EQ(f[4].start.vehicle, "mav1");
  EXPECT_EQ(f[6].parameters.switch_mask, 0x21);
  EXPECT_EQ(f[6].parameters.state, StuckState::closed);
  EXPECT_EQ(f[7].parameters.state, StuckState::open);
  EXPECT_EQ(f[9].parameters.direction, SerialDirection::both);
  EXPECT_EQ(f[10].parameters.direction, SerialDirection::to_driver);
  EXPECT_DOUBLE_EQ(f[11].parameters.latency_s, 0.05);
  EXPECT_EQ(f[14].kind, FaultKind::compass_failsafe);
  EXPECT_DOUBLE_EQ(f[14].parameters.field_gauss, FaultParameters::kDefaultCompassDisturbanceGauss);
  EXPECT_EQ(f[15].parameters.rotor, 2);
  EXPECT_EQ(f[16].parameters.gust_world_m_s, Eigen::Vector3d(6, 0, 0));
  EXPECT_EQ(f[20].parameters.camera, "bottom");
  EXPECT_EQ(f[20].device_name, "cameras");
  EXPECT_THAT(f[2].where, HasSubstr(".yaml:16"));  // the third entry's line
}

TEST(FaultSchedule, UnknownKindIsRejectedWithFileLineAndTheValidKinds) {
  const auto e = error_of("  - {device: mav1/fc, kind: gnss_wobble, at_s: 1}\n");
  EXPECT_THAT(e, HasSubstr("hilrig-faults-"));
  EXPECT_THAT(e, HasSubstr(".yaml:14: faults[0].kind"));
  EXPECT_THAT(e, HasSubstr("gnss_wobble"));
  for (const auto& k : fault_kinds()) EXPECT_THAT(e, HasSubstr(std::string(k.name)));
}

TEST(FaultSchedule, BadParametersAreRejectedWithFileAndLine) {
  EXPECT_THAT(error_of("  - device: mav1/fc\n"
                       "    kind: serial_byte_loss\n"
                       "    at_s: 1\n"
                       "    probability: 1.5\n"),
              HasSubstr(".yaml:17: faults[0].probability: expected"));
  EXPECT_THAT(error_of("  - {device: mav1/fc, kind: serial_byte_loss, at_s: 1}\n"),
              HasSubstr("faults[0].probability: missing"));
  EXPECT_THAT(error_of("  - {device: mav1/fc, kind: serial_byte_loss, at_s: 1, probability: 0.1, "
                       "latency_s: 2}\n"),
              HasSubstr("faults[0].latency_s: expected no such key for serial_byte_loss"));
  EXPECT_THAT(error_of("  - {device: mav1/fc, kind: serial_latency, at_s: 1, latency_s: 0.1, "
                       "direction: sideways}\n"),
              HasSubstr("one of both, to_driver, from_driver"));
  EXPECT_THAT(error_of("  - {device: mav1/feet, kind: foot_switch_stuck, at_s: 1, switches: [9], "
                       "state: closed}\n"),
              HasSubstr("switch indices 0-7"));
  EXPECT_THAT(error_of("  - {device: mav1/motors, kind: motor_failure, at_s: 1, rotor: 4, "
                       "thrust_scale: 0}\n"),
              HasSubstr("faults[0].rotor"));
  EXPECT_THAT(error_of("  - {device: world/wind, kind: wind_gust, at_s: 1, gust_world_m_s: [1, 2], "
                       "rise_time_s: 1}\n"),
              HasSubstr("a list of 3 numbers"));
  EXPECT_THAT(error_of("  - device: mav1/fc\n"
                       "    kind: compass_failsafe\n"
                       "    at_s: 1\n"
                       "    field_gauss: 12\n"),
              HasSubstr(".yaml:17: faults[0].field_gauss: expected"));
  EXPECT_THAT(
      error_of("  - {device: mav1/fc, kind: compass_failsafe, at_s: 1, field_gauss: strong}\n"),
      HasSubstr("faults[0].field_gauss"));
  EXPECT_THAT(
      error_of("  - {device: mav1/fc, kind: compass_failsafe, at_s: 1, field_gauss: -0.2}\n"),
      HasSubstr("faults[0].field_gauss"));
}

TEST(FaultSchedule, DevicesAndStartsAreChecked) {
  EXPECT_THAT(error_of("  - {device: mav1/feet, kind: compass_failsafe, at_s: 1}\n"),
              HasSubstr("a device compass_failsafe acts on: mav1/fc"));
  EXPECT_THAT(error_of("  - {device: mav7/fc, kind: compass_failsafe, at_s: 1}\n"),
              HasSubstr("a vehicle id of this scenario (mav1)"));
  EXPECT_THAT(error_of("  - {device: fc, kind: compass_failsafe, at_s: 1}\n"),
              HasSubstr("faults[0].device"));
  EXPECT_THAT(error_of("  - {device: mav1/fc, kind: compass_failsafe}\n"),
              HasSubstr("exactly one of at_s (a time) or when (a condition)"));
  EXPECT_THAT(error_of("  - {device: mav1/fc, kind: compass_failsafe, at_s: 1, when: "
                       "{height_above_m: 2}}\n"),
              HasSubstr("exactly one of at_s"));
  EXPECT_THAT(error_of("  - {device: mav1/fc, kind: compass_failsafe, when: {speed_m_s: 2}}\n"),
              HasSubstr("faults[0].when.speed_m_s: expected a condition key"));
  EXPECT_THAT(error_of("  - {device: world/wind, kind: wind_gust, when: {height_above_m: 2}, "
                       "gust_world_m_s: [1, 0, 0], rise_time_s: 1}\n"),
              HasSubstr("a world device has none of its own"));
  EXPECT_THAT(error_of("  - {device: mav1/fc, kind: compass_failsafe, at_s: 1, duration_s: 0}\n"),
              HasSubstr("faults[0].duration_s"));
}

// The camera is named at load time and checked against the MAV's cameras where the
// schedule is bound (the role's cameras come from models/cameras/roles.yaml).
TEST(FaultSchedule, CameraDisconnectNamesACameraTheMavCarries) {
  EXPECT_THAT(error_of("  - {device: mav1/cameras, kind: camera_disconnect, at_s: 1}\n"),
              HasSubstr(".yaml:14: faults[0].camera: missing"));
  EXPECT_THAT(error_of("  - {device: mav1/camera, kind: camera_disconnect, at_s: 1, camera: "
                       "bottom}\n"),
              HasSubstr("a device camera_disconnect acts on: mav1/cameras"));
  const auto s = load(
      "  - {device: mav1/cameras, kind: camera_disconnect, at_s: 1, camera: front}\n"
      "  - device: mav1/cameras\n"
      "    kind: camera_disconnect\n"
      "    at_s: 2\n"
      "    camera: left\n");
  std::string e = "no error";
  try {
    s.check_cameras("mav1/cameras", {"bottom", "front"});
  } catch (const ParameterError& error) {
    e = error.what();
  }
  EXPECT_THAT(e, HasSubstr("hilrig-faults-"));
  EXPECT_THAT(e, HasSubstr(".yaml:18: faults[1].camera: expected a camera of mav1: bottom, front, "
                           "got 'left'"));
  EXPECT_NO_THROW(s.check_cameras("mav1/cameras", {"left", "front"}));
  EXPECT_NO_THROW(s.check_cameras("mav2/cameras", {"bottom"})) << "another MAV's device";
}

TEST(FaultSchedule, SensorFaultsNeedRealisticSensors) {
  EXPECT_THAT(error_of("  - {device: mav1/gnss, kind: gnss_outage, at_s: 1}\n", "ideal"),
              HasSubstr("only with `sensors: realistic`"));
  EXPECT_EQ(error_of("  - {device: mav1/fc, kind: compass_failsafe, at_s: 1}\n", "ideal"),
            "no error");
}

TEST(FaultSchedule, TimeStartDurationEndAndCallback) {
  auto s = load(
      "  - {device: mav1/fc, kind: compass_failsafe, at_s: 1.0, duration_s: 0.5}\n"
      "  - {device: mav1/fc, kind: serial_disconnect, at_s: 1.2}\n");
  std::vector<std::string> seen;
  int second_listener = 0;
  s.add_event_listener([&](const FaultEvent&) { ++second_listener; });
  s.add_event_listener([&](const FaultEvent& e) {
    seen.push_back(std::string(to_string(e.kind)) + " " + std::string(to_string(e.phase)));
  });
  const std::vector<VehicleHeight> h{{"mav1", 0.0}};
  std::vector<FaultEvent> all;
  for (int k = 0; k <= 2000; ++k) {
    const auto& ev = s.step(k * 1e-3, h);
    all.insert(all.end(), ev.begin(), ev.end());
    if (k == 1100) {
      EXPECT_TRUE(s.active(0));
      EXPECT_FALSE(s.active(1));
    }
  }
  ASSERT_EQ(all.size(), 3u);
  EXPECT_NEAR(all[0].t_s, 1.0, 1e-9);
  EXPECT_EQ(all[0].phase, FaultPhase::start);
  EXPECT_NEAR(all[1].t_s, 1.2, 1e-9);
  EXPECT_EQ(all[1].device, "mav1/fc");
  EXPECT_NEAR(all[2].t_s, 1.5, 1e-9);
  EXPECT_EQ(all[2].phase, FaultPhase::end);
  EXPECT_EQ(all[2].index, 0u);
  EXPECT_TRUE(s.active(1));  // no duration: to the end of the run
  EXPECT_EQ(s.active_indices(), (std::vector<std::size_t>{1}));
  const auto& last = s.finish(2.0);
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0].index, 1u);
  EXPECT_EQ(seen, (std::vector<std::string>{"compass_failsafe start", "serial_disconnect start",
                                            "compass_failsafe end", "serial_disconnect end"}));
  EXPECT_EQ(s.history().size(), 4u);
  EXPECT_EQ(second_listener, 4);
}

TEST(FaultSchedule, HeightConditionsStartOnTheFirstStepTheyHold) {
  auto s = load(
      "  - {device: mav1/lidar, kind: lidar_sunlight, when: {height_above_m: 6}, "
      "duration_s: 2}\n"
      "  - {device: mav1/feet, kind: foot_switch_stuck, when: {height_below_m: 1}, "
      "switches: [3], state: open}\n");
  // Climb at 1 m/s to 8 m, then descend at 1 m/s.
  std::optional<double> sun_start, sun_end, stuck_start;
  for (int k = 0; k <= 16000; ++k) {
    const double t = k * 1e-3;
    const double h = t < 8.0 ? t : 16.0 - t;
    const std::vector<VehicleHeight> heights{{"mav1", h}};
    for (const auto& e : s.step(t, heights)) {
      if (e.index == 0 && e.phase == FaultPhase::start) sun_start = t;
      if (e.index == 0 && e.phase == FaultPhase::end) sun_end = t;
      if (e.index == 1 && e.phase == FaultPhase::start) stuck_start = t;
    }
  }
  ASSERT_TRUE(sun_start && sun_end && stuck_start);
  EXPECT_NEAR(*sun_start, 6.001, 1e-6);  // the first step strictly above 6 m
  EXPECT_NEAR(*sun_end, 8.001, 1.1e-3);  // 2 s later, within a step of rounding
  // Below 1 m counts only after having been at or above it (not on the ground at the start).
  EXPECT_NEAR(*stuck_start, 15.001, 1e-6);
}

}  // namespace
}  // namespace rig::faults
