// The emulated N1 against the spec: version reply and activation codes,
// control authority and the RC switch, arm and task ACK codes with the
// flight-status sequence, movement clamping and the brake timeout, the
// broadcast schedule and its 1/400 s timestamps, reply latency, encryption,
// repeated requests, and garbage input. The vehicle is a kinematic stand-in.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <random>

#include "fc_harness.hpp"

namespace rig::devices::testing {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(FcEmulator, VersionReplyBeforeActivation) {
  FcHarness h;
  h.run(0.01);
  const auto q = h.send(dji::VersionQuery{});
  const auto sent_at = h.t_ns;
  h.run(0.01);
  const auto a = h.ack(q);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->header.session, 2);
  const auto r = dji::VersionReply::decode(a->data);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->code, dji::kVersionNotActivated);
  EXPECT_EQ(r->serial, h.params.serial_number);
  EXPECT_EQ(r->serial.size(), 10U);
  const auto hw = dji::parse_version_name(r->name);
  ASSERT_TRUE(hw);
  EXPECT_EQ(hw->hardware, "M100");
  EXPECT_EQ(hw->firmware, 0x03010A00U);
  for (int b = 0; b < 4; ++b) EXPECT_NE((r->version_crc >> (8 * b)) & 0xFF, 0U);
  EXPECT_EQ(a->t_ns - sent_at, std::llround(h.params.reply_latency_s * 1e9))
      << "the ACK leaves one model latency after the request";
}

TEST(FcEmulator, ActivationCodes) {
  struct Case {
    dji::ActivateRequest req;
    int code;
  };
  const std::vector<Case> cases{
      {{kAppId, 2, 0x03010A00, {}}, 0},
      {{kAppId + 1, 2, 0x03010A00, {}}, 6},  // unknown app: server refused
      {{kAppId, 3, 0x03010A00, {}}, 8},      // wrong API level: SDK version error
      {{kAppId, 2, 0x03010900, {}}, 1},      // firmware not echoed: parameter error
  };
  for (const auto& c : cases) {
    FcHarness h;
    EXPECT_EQ(h.code(h.send(c.req)), c.code);
    EXPECT_EQ(h.fc.activated(), c.code == 0);
    const auto q = h.send(dji::VersionQuery{});
    h.run(0.005);
    ASSERT_TRUE(h.ack(q));
    const auto vr = dji::VersionReply::decode(h.ack(q)->data);
    ASSERT_TRUE(vr);
    EXPECT_EQ(vr->code, c.code == 0 ? dji::kVersionActivated : dji::kVersionNotActivated);
  }
  auto scenario = FcHarness::default_scenario();
  scenario.forced_activation_result = dji::ActivationResult::no_internet;
  FcHarness h(scenario);
  EXPECT_EQ(h.code(h.send(dji::ActivateRequest{kAppId, 2, 0x03010A00, {}})), 5);
}

TEST(FcEmulator, ControlCommandsBeforeActivationAreIgnored) {
  FcHarness h;
  EXPECT_EQ(h.code(h.send(dji::ControlAuthorityRequest{true})), -1);
  EXPECT_EQ(h.fc.counters().not_activated, 1U);
  EXPECT_FALSE(h.fc.has_authority());
}

TEST(FcEmulator, ControlAuthorityOnlyInF) {
  FcHarness h;
  ASSERT_EQ(h.code(h.send(dji::ActivateRequest{kAppId, 2, 0x03010A00, {}})), 0);
  h.vehicle.s.rc.mode = RcMode::p;
  EXPECT_EQ(h.code(h.send(dji::ControlAuthorityRequest{true})), 0x0000);
  EXPECT_FALSE(h.fc.has_authority());
  h.vehicle.s.rc.mode = RcMode::f;
  EXPECT_EQ(h.code(h.send(dji::ControlAuthorityRequest{true})), 0x0002);
  EXPECT_TRUE(h.fc.has_authority());
  EXPECT_EQ(h.code(h.send(dji::ControlAuthorityRequest{false})), 0x0001);
  EXPECT_FALSE(h.fc.has_authority());
}

TEST(FcEmulator, LeavingFRevokesAuthorityWithThePush) {
  FcHarness h;
  h.activate_and_obtain();
  h.run(0.1);
  EXPECT_TRUE(h.pushes<dji::LostAuthority>().empty());
  h.vehicle.s.rc.mode = RcMode::a;
  const auto switched_at = h.t_ns;
  h.run(0.05);
  EXPECT_FALSE(h.fc.has_authority());
  const auto lost = h.pushes<dji::LostAuthority>();
  ASSERT_EQ(lost.size(), 1U);
  EXPECT_EQ(lost[0].first.reason, 0x04);
  EXPECT_LE(lost[0].second - switched_at, 2'000'000) << "pushed within a control step";
  // Broadcast says the RC flies it now, and movement control is ignored.
  h.send(dji::MovementControl{*dji::MovementMode::from_byte(0x48), 1, 0, 0, 0}, 0);
  EXPECT_EQ(h.fc.counters().movement_ignored, 1U);
  // Back to F does not give authority back by itself.
  h.vehicle.s.rc.mode = RcMode::f;
  h.run(0.05);
  EXPECT_FALSE(h.fc.has_authority());
}

// The compass failsafe follows the magnetometer's disturbance flag, debounced both
// ways by the times in models/devices/flight_controller.yaml.
TEST(FcEmulator, CompassFailsafeEngagesAfterTheDebounceAndEndsAfterTheRecovery) {
  FcHarness h;
  h.activate_and_obtain();
  const double debounce_s = h.params.compass_failsafe_debounce_s;
  const double recovery_s = h.params.compass_recovery_s;
  ASSERT_GT(debounce_s, 0.1);
  // Spikes shorter than the debounce (noise) change nothing.
  for (int i = 0; i < 3; ++i) {
    h.vehicle.s.magnetometer_disturbed = true;
    h.run(debounce_s - 0.05);
    h.vehicle.s.magnetometer_disturbed = false;
    h.run(0.01);
  }
  EXPECT_TRUE(h.fc.has_authority());
  EXPECT_FALSE(h.fc.compass_failsafe());
  // A lasting disturbance: the push comes one debounce after its start.
  h.vehicle.s.magnetometer_disturbed = true;
  const std::int64_t disturbed_at = h.t_ns;
  h.run(debounce_s + 0.05);
  EXPECT_TRUE(h.fc.compass_failsafe());
  EXPECT_FALSE(h.fc.has_authority());
  const auto lost = h.pushes<dji::LostAuthority>();
  ASSERT_EQ(lost.size(), 1U);
  EXPECT_NEAR((lost[0].second - disturbed_at) * 1e-9, debounce_s, 0.0015);
  EXPECT_EQ(h.code(h.send(dji::ControlAuthorityRequest{true})), 0x0006);
  // Consistent again: refused until the recovery time has passed, then granted.
  h.vehicle.s.magnetometer_disturbed = false;
  h.run(recovery_s - 0.1);
  EXPECT_TRUE(h.fc.compass_failsafe());
  EXPECT_EQ(h.code(h.send(dji::ControlAuthorityRequest{true})), 0x0006);
  h.run(0.1);
  EXPECT_FALSE(h.fc.compass_failsafe());
  EXPECT_FALSE(h.fc.has_authority()) << "authority is not given back by itself";
  EXPECT_EQ(h.code(h.send(dji::ControlAuthorityRequest{true})), 0x0002);
  EXPECT_EQ(h.fc.counters().compass_failsafes, 1U);
  EXPECT_EQ(h.fc.counters().refused_in_failsafe, 2U);
}

// Item 6 carries the magnetometer's field in the configured raw scale.
TEST(FcEmulator, MagnetometerItemCarriesTheVehiclesFieldInRawCounts) {
  FcHarness h;
  h.activate_and_obtain();
  dji::BroadcastFrequency f;
  f.codes.fill(static_cast<std::uint8_t>(dji::FrequencyCode::keep));
  f.codes[6] = static_cast<std::uint8_t>(dji::FrequencyCode::hz50);
  ASSERT_EQ(h.code(h.send(f)), 0);
  h.vehicle.s.magnetometer_body_gauss = Eigen::Vector3d(0.251, -0.0304, 1.0e9);
  h.run(0.1);
  const double scale = h.params.magnetometer_counts_per_gauss;
  int seen = 0;
  for (const auto& [fd, t_ns] : h.pushes<dji::FlightData>()) {
    if (!fd.has(dji::BroadcastItem::magnetometer) || t_ns < h.t_ns - 50'000'000) continue;
    ++seen;
    EXPECT_EQ(fd.magnetometer.x, std::lround(0.251 * scale));
    EXPECT_EQ(fd.magnetometer.y, std::lround(-0.0304 * scale));
    EXPECT_EQ(fd.magnetometer.z, 32767) << "beyond the int16 range: saturated, not wrapped";
  }
  EXPECT_GE(seen, 2);
}

TEST(FcEmulator, ArmCodes) {
  FcHarness h;
  ASSERT_EQ(h.code(h.send(dji::ActivateRequest{kAppId, 2, 0x03010A00, {}})), 0);
  EXPECT_EQ(h.code(h.send(dji::ArmRequest{true})), 1) << "needs control";
  ASSERT_EQ(h.code(h.send(dji::ControlAuthorityRequest{true})), 2);
  EXPECT_EQ(h.code(h.send(dji::ArmRequest{true})), 0);
  EXPECT_TRUE(h.vehicle.s.motors_on);
  EXPECT_EQ(h.code(h.send(dji::ArmRequest{true})), 2) << "already armed";
  EXPECT_EQ(h.code(h.send(dji::ArmRequest{false})), 0);
  EXPECT_FALSE(h.vehicle.s.motors_on);
  EXPECT_EQ(h.code(h.send(dji::TaskRequest{1, dji::TaskCommand::take_off})), 2);
  h.run(3.0);
  EXPECT_EQ(h.code(h.send(dji::ArmRequest{false})), 3) << "in air";
}

TEST(FcEmulator, TakeOffAndLandingStatusSequence) {
  FcHarness h;
  h.activate_and_obtain();
  EXPECT_EQ(h.code(h.send(dji::TaskRequest{1, dji::TaskCommand::land})), 1) << "not in air";
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::standby);
  EXPECT_EQ(h.code(h.send(dji::TaskRequest{2, dji::TaskCommand::take_off})), 2);
  EXPECT_EQ(h.code(h.send(dji::TaskRequest{3, dji::TaskCommand::take_off})), 1) << "already";
  h.run(4.0);
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::in_air);
  EXPECT_GE(h.vehicle.s.height_above_takeoff_m, h.params.takeoff_complete_height_m);
  EXPECT_EQ(h.code(h.send(dji::TaskRequest{4, dji::TaskCommand::land})), 2);
  h.run(5.0);
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::standby);
  EXPECT_FALSE(h.vehicle.s.motors_on) << "motors stop after finishing landing";

  // The sequence the broadcasts reported, without repeats.
  std::vector<int> seen;
  for (const auto& [fd, t] : h.pushes<dji::FlightData>()) {
    if (fd.has(dji::BroadcastItem::flight_status) &&
        (seen.empty() || seen.back() != fd.flight_status)) {
      seen.push_back(fd.flight_status);
    }
  }
  EXPECT_EQ(seen, (std::vector<int>{1, 2, 3, 4, 5, 1}));
}

TEST(FcEmulator, TakeOffEndsWhenItsTaskIsDoneEvenIfTheFusedHeightReadsLow) {
  // The barometer's ground effect can hold the fused height below the in-air
  // threshold while the aircraft hovers at its take-off height.
  FcHarness h;
  h.vehicle.takeoff_height_m = 0.6 * h.params.takeoff_complete_height_m;
  h.vehicle.task_climb_rate_m_s = 0.3;  // little overshoot past the task's height
  h.activate_and_obtain();
  ASSERT_EQ(h.code(h.send(dji::TaskRequest{2, dji::TaskCommand::take_off})), 2);
  h.run(6.0);
  ASSERT_TRUE(h.vehicle.s.takeoff_task_done);
  ASSERT_LT(h.vehicle.s.height_above_takeoff_m, h.params.takeoff_complete_height_m);
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::in_air);
}

TEST(FcEmulator, OffTheGroundWithMotorsOffIsNotFlight) {
  // The airframe settling onto its feet at start-up (or carried by hand) lifts the gear
  // off the ground without any thrust: the N1 stays in standby.
  FcHarness h;
  h.activate_and_obtain();
  h.vehicle.s.on_ground = false;
  h.vehicle.s.height_above_takeoff_m = 0.5;  // sinks back under gravity, motors off
  h.run(0.2);
  ASSERT_FALSE(h.vehicle.s.on_ground);
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::standby);
  h.vehicle.s.motors_on = true;  // a thrust take-off under movement control
  h.vehicle.s.height_above_takeoff_m = 0.5;
  h.run(0.05);
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::in_air);
}

// A dead rotor at take-off: the MAV tips on its pads (every switch open, the body a
// few centimetres up). The N1 judges lift-off by its own height, so it is still on
// the ground in standby and accepts the disarm the onboard computer sends.
TEST(FcEmulator, TippingOnThePadsIsNoLiftOffAndTheDisarmIsAccepted) {
  FcHarness h;
  h.activate_and_obtain();
  h.vehicle.s.motors_on = true;
  h.vehicle.s.on_ground = false;
  h.vehicle.s.height_above_takeoff_m = 0.09;
  h.run(0.5);
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::standby);
  EXPECT_EQ(h.code(h.send(dji::ArmRequest{false})), 0) << "disarmed on the ground";
  EXPECT_FALSE(h.vehicle.s.motors_on);
  h.vehicle.s.motors_on = true;
  h.vehicle.s.height_above_takeoff_m = h.params.liftoff_height_m + 0.05;
  h.run(0.05);
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::in_air) << "lifted off by its own height";
}

TEST(FcEmulator, TasksNeedAuthorityAndGoHomeNeedsGps) {
  FcHarness h;
  ASSERT_EQ(h.code(h.send(dji::ActivateRequest{kAppId, 2, 0x03010A00, {}})), 0);
  EXPECT_EQ(h.code(h.send(dji::TaskRequest{1, dji::TaskCommand::take_off})), 1);
  ASSERT_EQ(h.code(h.send(dji::ControlAuthorityRequest{true})), 2);
  ASSERT_EQ(h.code(h.send(dji::TaskRequest{2, dji::TaskCommand::take_off})), 2);
  h.run(4.0);
  h.vehicle.s.gps_health = 1;
  EXPECT_EQ(h.code(h.send(dji::TaskRequest{3, dji::TaskCommand::go_home})), 1);
  h.vehicle.s.gps_health = 5;
  EXPECT_EQ(h.code(h.send(dji::TaskRequest{4, dji::TaskCommand::go_home})), 2);
  EXPECT_EQ(h.vehicle.task, FcTask::go_home);
}

TEST(FcEmulator, MovementIsConvertedAndClampedToTheLimits) {
  FcHarness h;
  h.activate_and_obtain();
  // The paper's mode: tilt angles, climb rate, yaw rate, body frame.
  dji::MovementMode mpc{dji::HorizontalMode::angle_deg, dji::VerticalMode::velocity_m_s,
                        dji::YawMode::rate_deg_s, dji::HorizontalFrame::body, false};
  h.send(dji::MovementControl{mpc, 10, -50, 9, 400}, 0);
  ASSERT_TRUE(h.vehicle.last_setpoint);
  auto sp = *h.vehicle.last_setpoint;
  EXPECT_EQ(sp.horizontal, FcSetpoint::Horizontal::tilt);
  EXPECT_EQ(sp.frame, FcSetpoint::Frame::body);
  EXPECT_NEAR(sp.xy.x(), 10 * kDeg, 1e-9);
  EXPECT_NEAR(sp.xy.y(), -h.params.max_tilt_rad, 1e-9);
  EXPECT_NEAR(sp.z, h.params.max_vertical_velocity_m_s, 1e-9);
  EXPECT_NEAR(sp.yaw, h.params.max_yaw_rate_rad_s, 1e-9);
  EXPECT_NEAR(h.params.max_tilt_rad, 30 * kDeg, 1e-12);
  EXPECT_EQ(h.fc.counters().movement_clamped, 1U);

  h.send(dji::MovementControl{*dji::MovementMode::from_byte(0x48), 25, -3, -1, -30}, 0);
  sp = *h.vehicle.last_setpoint;
  EXPECT_EQ(sp.horizontal, FcSetpoint::Horizontal::velocity);
  EXPECT_EQ(sp.frame, FcSetpoint::Frame::ground);
  EXPECT_DOUBLE_EQ(sp.xy.x(), h.params.max_horizontal_velocity_m_s);
  EXPECT_DOUBLE_EQ(sp.xy.y(), -3);
  EXPECT_DOUBLE_EQ(sp.z, -1);
  EXPECT_NEAR(sp.yaw, -30 * kDeg, 1e-6);

  h.send(dji::MovementControl{*dji::MovementMode::from_byte(0x91), 2, 3, 500, 270}, 0);
  sp = *h.vehicle.last_setpoint;
  EXPECT_EQ(sp.horizontal, FcSetpoint::Horizontal::position_offset);
  EXPECT_EQ(sp.vertical, FcSetpoint::Vertical::height);
  EXPECT_DOUBLE_EQ(sp.z, h.params.max_height_m);
  EXPECT_EQ(sp.yaw_mode, FcSetpoint::Yaw::angle);
  EXPECT_NEAR(sp.yaw, -90 * kDeg, 1e-6) << "heading wrapped to [-pi, pi]";
  EXPECT_TRUE(sp.stable);

  dji::MovementMode thrust{dji::HorizontalMode::angle_deg, dji::VerticalMode::thrust_pct,
                           dji::YawMode::angle_deg, dji::HorizontalFrame::ground, false};
  h.send(dji::MovementControl{thrust, 0, 0, 140, 0}, 0);
  EXPECT_DOUBLE_EQ(h.vehicle.last_setpoint->z, 1.0);

  const int before = h.vehicle.setpoints;
  h.send(dji::MovementControl{thrust, std::nanf(""), 0, 50, 0}, 0);
  EXPECT_EQ(h.vehicle.setpoints, before) << "non-finite commands are dropped";
  EXPECT_EQ(h.fc.counters().movement_ignored, 1U);
}

TEST(FcEmulator, ObserverSeesEveryBroadcastOnTheWireAndEveryAcceptedMovement) {
  FcHarness h;
  std::vector<std::pair<dji::FlightData, std::int64_t>> seen;
  std::vector<std::tuple<dji::MovementControl, bool, std::int64_t>> moves;
  h.fc.set_observer({.broadcast = [&](const dji::FlightData& fd,
                                      std::int64_t t_ns) { seen.emplace_back(fd, t_ns); },
                     .movement = [&](const dji::MovementControl& m, bool clamped,
                                     std::int64_t t_ns) { moves.emplace_back(m, clamped, t_ns); }});
  h.run(0.5);
  const dji::MovementMode mpc{dji::HorizontalMode::angle_deg, dji::VerticalMode::velocity_m_s,
                              dji::YawMode::rate_deg_s, dji::HorizontalFrame::body, false};
  h.send(dji::MovementControl{mpc, 1, 2, 3, 4}, 0);
  EXPECT_TRUE(moves.empty()) << "without authority the frame is ignored, not observed";
  h.activate_and_obtain();
  h.send(dji::MovementControl{mpc, 1, -50, 0.5f, 4}, 0);
  ASSERT_EQ(moves.size(), 1u);
  EXPECT_EQ(std::get<0>(moves[0]), (dji::MovementControl{mpc, 1, -50, 0.5f, 4}))
      << "as received, before clamping";
  EXPECT_TRUE(std::get<1>(moves[0]));
  EXPECT_EQ(std::get<2>(moves[0]), h.t_ns);
  h.run(0.1);
  const auto wire = h.pushes<dji::FlightData>();
  ASSERT_EQ(seen.size(), wire.size()) << "one call per broadcast that left";
  for (std::size_t i = 0; i < wire.size(); ++i) {
    EXPECT_TRUE(seen[i].first.same_items(wire[i].first)) << i;
    EXPECT_EQ(seen[i].second, wire[i].second) << i;
  }
}

TEST(FcEmulator, BrakesAndHoversWhenCommandsStop) {
  FcHarness h;
  h.activate_and_obtain();
  ASSERT_EQ(h.code(h.send(dji::TaskRequest{1, dji::TaskCommand::take_off})), 2);
  h.run(3.0);
  const auto mode = *dji::MovementMode::from_byte(0x48);
  for (int i = 0; i < 50; ++i) {  // 1 s at 50 Hz
    h.send(dji::MovementControl{mode, 2, 0, 0, 0}, 0);
    h.run(0.02);
  }
  EXPECT_EQ(h.vehicle.brakes, 0);
  EXPECT_GT(h.vehicle.s.v_ground_m_s.x(), 1.5);
  h.run(h.params.movement_timeout_s - 0.03);
  EXPECT_EQ(h.vehicle.brakes, 0) << "not before the timeout";
  h.run(0.03);
  EXPECT_EQ(h.vehicle.brakes, 1);
  EXPECT_EQ(h.fc.counters().movement_timeouts, 1U);
  h.run(2.0);
  EXPECT_EQ(h.vehicle.brakes, 1) << "once per silence";
  EXPECT_NEAR(h.vehicle.s.v_ground_m_s.norm(), 0.0, 0.01) << "hovering";
}

TEST(FcEmulator, DefaultBroadcastRatesAndTimestamps) {
  FcHarness h;
  h.run(2.0);
  std::array<int, dji::kBroadcastItems> count{};
  std::vector<std::uint32_t> ticks;
  for (const auto& [fd, t] : h.pushes<dji::FlightData>()) {
    if (t <= 1'000'000'000 || t > 2'000'000'000) continue;  // the second second
    for (std::size_t i = 0; i < dji::kBroadcastItems; ++i) {
      if (fd.flag & (1U << i)) ++count[i];
    }
    if (fd.has(dji::BroadcastItem::time)) {
      ticks.push_back(fd.time.ticks);
      EXPECT_EQ(static_cast<std::int64_t>(fd.time.ticks) * 2'500'000 + fd.time.ns, t)
          << "timestamp is the frame's simulated time in 1/400 s ticks";
    }
  }
  EXPECT_EQ(count, (std::array<int, dji::kBroadcastItems>{100, 100, 100, 100, 100, 100, 0, 50, 50,
                                                          10, 1, 0}));
  for (std::size_t i = 1; i < ticks.size(); ++i) EXPECT_EQ(ticks[i] - ticks[i - 1], 4U);
}

TEST(FcEmulator, FrequencyCommandChangesRates) {
  FcHarness h;
  dji::BroadcastFrequency f;
  f.codes.fill(5);  // keep
  f.codes[0] = 3;   // time 50 Hz
  f.codes[1] = 2;   // quaternion 10 Hz
  f.codes[9] = 4;   // flight status 100 Hz
  f.codes[10] = 0;  // battery off
  f.codes[11] = 1;  // control device 1 Hz
  EXPECT_EQ(h.code(h.send(f)), 0);
  const auto& r = h.fc.broadcast_rates_hz();
  EXPECT_EQ(r[0], 50U);
  EXPECT_EQ(r[1], 10U);
  EXPECT_EQ(r[2], 100U) << "kept";
  EXPECT_EQ(r[9], 100U);
  EXPECT_EQ(r[10], 0U);
  EXPECT_EQ(r[11], 1U);
  f.codes[3] = 6;
  EXPECT_EQ(h.code(h.send(f)), 1) << "parameter error";
  EXPECT_EQ(h.fc.broadcast_rates_hz()[3], 100U) << "nothing applied";
  h.rx.clear();
  h.run(1.0);
  int with_q = 0, with_time = 0;
  for (const auto& [fd, t] : h.pushes<dji::FlightData>()) {
    with_q += fd.has(dji::BroadcastItem::quaternion);
    with_time += fd.has(dji::BroadcastItem::time);
  }
  EXPECT_EQ(with_q, 10);
  EXPECT_EQ(with_time, 50);
}

TEST(FcEmulator, BroadcastCarriesTheVehicleStateInWireConventions) {
  FcHarness h;
  h.vehicle.s.v_ground_m_s = {1.0, -2.0, -0.5};  // NED: climbing at 0.5 m/s
  h.vehicle.s.latitude_rad = 0.4;
  h.vehicle.s.height_above_takeoff_m = 0.0;
  h.vehicle.s.battery_pct = 87.4;
  h.vehicle.s.rc.mode = RcMode::p;
  h.vehicle.s.rc.gear_up = false;
  h.vehicle.s.rc.throttle = 0.5;
  h.fc.step(0);
  std::vector<TimedBytes> out;
  h.fc.pop_due(0, out);
  ASSERT_EQ(out.size(), 1U);
  std::optional<dji::FlightData> fd;
  h.parser.feed(out[0].bytes, [&](const dji::FrameView& v) {
    EXPECT_EQ(v.header.session, 0);
    fd = dji::FlightData::decode(v.payload());
  });
  ASSERT_TRUE(fd);
  EXPECT_FLOAT_EQ(fd->velocity.v_ground_m_s.z, 0.5F) << "wire velocity z is up";
  EXPECT_FLOAT_EQ(fd->velocity.v_ground_m_s.y, -2.0F);
  EXPECT_DOUBLE_EQ(fd->position.latitude_rad, 0.4);
  EXPECT_EQ(fd->battery_pct, 87);
  EXPECT_EQ(fd->rc.mode, -8000);
  EXPECT_EQ(fd->rc.gear, -4545);
  EXPECT_EQ(fd->rc.throttle, 5000);
  EXPECT_EQ(fd->flight_status, 1);
}

TEST(FcEmulator, RepeatedRequestGetsTheSameAckAndRunsOnce) {
  FcHarness h;
  h.activate_and_obtain();
  const auto f = dji::make_message(dji::FrameHeader{5, false, dji::Encryption::none, 900},
                                   dji::TaskRequest{1, dji::TaskCommand::take_off});
  h.fc.receive(f.view(), h.t_ns);
  h.run(0.005);
  h.fc.receive(f.view(), h.t_ns);
  h.run(0.005);
  int acks = 0;
  for (const auto& r : h.rx) acks += r.header.is_ack && r.header.seq == 900;
  EXPECT_EQ(acks, 2);
  EXPECT_EQ(h.fc.counters().acks_resent, 1U);
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::taking_off);
}

TEST(FcEmulator, EncryptedRequestsGetEncryptedAcksAndAWrongKeyAnEncodeError) {
  FcHarness h;
  ASSERT_EQ(h.code(h.send(dji::ActivateRequest{kAppId, 2, 0x03010A00, {}})), 0);
  const dji::AesEcb right(*dji::parse_app_key(kAppKey));
  const dji::AesEcb wrong(*dji::parse_app_key(std::string(64, 'e')));
  const auto q = h.send(dji::ControlAuthorityRequest{true}, 3, dji::Encryption::aes, &right);
  h.run(0.005);
  const auto raw = std::find_if(h.rx.begin(), h.rx.end(), [&](const Received& r) {
    return r.header.is_ack && r.header.seq == q;
  });
  EXPECT_EQ(raw, h.rx.end()) << "our plaintext parser cannot read the encrypted ACK";
  EXPECT_EQ(h.parser.counters().of(dji::Rejection::no_key), 1U);
  h.parser.set_cipher(&right);
  const auto q2 = h.send(dji::ControlAuthorityRequest{true}, 4, dji::Encryption::aes, &right);
  h.run(0.005);
  ASSERT_TRUE(h.ack(q2));
  EXPECT_EQ(h.ack(q2)->header.encryption, dji::Encryption::aes);
  EXPECT_EQ(dji::AckCode::decode(h.ack(q2)->data)->code, 2);
  EXPECT_TRUE(h.fc.has_authority());

  const auto q3 =
      h.send(dji::TaskRequest{1, dji::TaskCommand::take_off}, 6, dji::Encryption::aes, &wrong);
  h.run(0.005);
  ASSERT_TRUE(h.ack(q3));
  EXPECT_EQ(h.ack(q3)->header.encryption, dji::Encryption::none);
  EXPECT_EQ(dji::AckCode::decode(h.ack(q3)->data)->code, 2) << "encode error";
  EXPECT_EQ(h.fc.flight_status(), dji::FlightStatus::standby) << "nothing ran";
}

// Lockstep needs it: the same inputs at the same simulated times give the
// same bytes at the same stamps.
TEST(FcEmulator, SameInputsGiveByteIdenticalOutput) {
  auto run = [] {
    FcHarness h;
    std::vector<std::uint8_t> all;
    auto drain = [&](double s) {
      const auto steps = static_cast<int>(s * 1000 + 0.5);
      std::vector<TimedBytes> out;
      for (int i = 0; i < steps; ++i) {
        h.t_ns += 1'000'000;
        h.vehicle.step(1e-3);
        h.fc.step(h.t_ns);
        out.clear();
        h.fc.pop_due(h.t_ns, out);
        for (const auto& o : out) {
          for (int b = 0; b < 8; ++b) all.push_back(static_cast<std::uint8_t>(o.t_ns >> (8 * b)));
          all.insert(all.end(), o.bytes.begin(), o.bytes.end());
        }
      }
    };
    h.send(dji::VersionQuery{});
    h.send(dji::ActivateRequest{kAppId, 2, 0x03010A00, {}});
    drain(0.01);
    h.send(dji::ControlAuthorityRequest{true});
    h.send(dji::TaskRequest{1, dji::TaskCommand::take_off});
    drain(3.0);
    for (int i = 0; i < 50; ++i) {
      h.send(dji::MovementControl{*dji::MovementMode::from_byte(0x48), 1.5F, -0.5F, 0.2F, 10}, 0);
      drain(0.02);
    }
    h.send(dji::TaskRequest{2, dji::TaskCommand::land});
    drain(4.0);
    return all;
  };
  const auto a = run();
  const auto b = run();
  EXPECT_GT(a.size(), 50'000U);
  EXPECT_TRUE(a == b) << "outputs differ";
}

TEST(FcEmulator, GarbageNeverCrashesAndIsCounted) {
  FcHarness h;
  std::mt19937_64 rng(5);
  std::vector<std::uint8_t> junk(100000);
  for (auto& b : junk) b = rng() % 8 == 0 ? 0xAA : static_cast<std::uint8_t>(rng());
  for (std::size_t i = 0; i < junk.size(); i += 97) {
    h.fc.receive(
        std::span<const std::uint8_t>(junk).subspan(i, std::min<std::size_t>(97, junk.size() - i)),
        h.t_ns);
    h.run(0.001);
  }
  // Well-formed frames with unknown commands or bad payloads are counted too.
  const std::array<std::uint8_t, 3> bad{0x07, 0x07, 0x00};
  const auto f = dji::make_frame(dji::FrameHeader{2, false, dji::Encryption::none, 1}, bad);
  h.fc.receive(f.view(), h.t_ns);
  EXPECT_GT(h.fc.parser_counters().of(dji::Rejection::bad_header_crc), 0U);
  EXPECT_EQ(h.fc.counters().unknown_commands, 1U);
  EXPECT_FALSE(h.fc.activated());
  // Still answers afterwards.
  const auto q = h.send(dji::VersionQuery{});
  h.run(0.005);
  EXPECT_TRUE(h.ack(q));
}

}  // namespace
}  // namespace rig::devices::testing
