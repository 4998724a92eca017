// The emulators' rate limiting and content on simulated time, and the drivers'
// decoding fed directly (no port), so both ends are checked deterministically.
#include <gtest/gtest.h>

#include "autonomy/drivers/foot_switch_driver.hpp"
#include "autonomy/drivers/gnss_driver.hpp"
#include "firmware_bridge/gnss/stream_decoder.hpp"
#include "harness.hpp"
#include "rig/devices/foot_switch_emulator.hpp"
#include "rig/devices/gnss_receiver_emulator.hpp"
#include "rig/devices/payload_node_emulator.hpp"

namespace devices_test {
namespace {

namespace gnss = firmware_bridge::gnss;
namespace fsw = firmware_bridge::footswitch;
namespace pl = firmware_bridge::payload;

gnss::GnssFix a_fix() {
  gnss::GnssFix f;
  f.fix_type = gnss::FixType::kFix3D;
  f.latitude_deg = 24.42;
  f.longitude_deg = 54.43;
  f.utc_time_ns = 1'489'838'400'000'000'000LL;
  f.time_valid = true;
  f.satellites_used = 12;
  for (std::uint16_t p = 1; p <= 12; ++p) f.in_view.push_back({p, 30, 100, 40});
  return f;
}

TEST(GnssReceiverEmulator, FiveEpochsPerSecondOnSimulatedTime) {
  const auto config =
      rig::devices::GnssReceiverConfig::load(load_model("devices/gnss_receiver.yaml"));
  ASSERT_DOUBLE_EQ(config.rate_hz, 5.0);
  rig::devices::GnssReceiverEmulator e(config);
  gnss::GnssStreamDecoder d;
  std::vector<gnss::GnssFix> fixes;
  std::size_t largest = 0;
  for (int ms = 0; ms < 10'000; ++ms) {  // 10 s at 1 kHz
    if (auto bytes = e.update(ms * 1e-3, a_fix())) {
      d.feed(*bytes, fixes);
      largest = std::max(largest, bytes->size());
    }
  }
  EXPECT_EQ(e.epochs(), 50u);
  EXPECT_EQ(fixes.size(), 100u);  // one NMEA and one UBX fix per epoch
  EXPECT_EQ(d.counters().bad(), 0u);
  // An epoch fits in its period on the configured line (8N1: 10 bits per byte).
  EXPECT_LT(static_cast<double>(largest) * 10.0 / config.baud_rate, 1.0 / config.rate_hz);
}

TEST(GnssReceiverEmulator, NmeaOnlyAndUbxOnly) {
  rig::devices::GnssReceiverConfig c;
  c.output_ubx = false;
  const auto nmea = rig::devices::GnssReceiverEmulator(c).make_epoch(a_fix());
  EXPECT_EQ(nmea.front(), '$');
  EXPECT_EQ(std::count(nmea.begin(), nmea.end(), 0xB5), 0);
  c.output_ubx = true;
  c.output_nmea = false;
  const auto ubx = rig::devices::GnssReceiverEmulator(c).make_epoch(a_fix());
  EXPECT_EQ(ubx.size(), 100u);
  EXPECT_EQ(ubx[0], 0xB5);
}

TEST(GnssFixFromMeasurement, ArenaOffsetsBecomeGeodeticAndOutagesNoFix) {
  const gnss::LocalTangentFrame frame({24.4230567, 54.4346789, 5.0});
  rig::sensors::GnssMeasurement m;
  m.has_fix = true;
  m.p_ned_m = {30.0, -40.0, -2.0};
  m.v_ned_m_s = {1.0, 2.0, 3.0};
  m.satellites_used = 9;
  m.hdop = 1.0;
  const auto f = rig::devices::gnss_fix_from_measurement(m, frame, -31.2, 123);
  EXPECT_EQ(f.fix_type, gnss::FixType::kFix3D);
  const gnss::Ned back = frame.to_ned({f.latitude_deg, f.longitude_deg, f.altitude_msl_m - 31.2});
  EXPECT_NEAR(back.north_m, 30.0, 1e-6);
  EXPECT_NEAR(back.east_m, -40.0, 1e-6);
  EXPECT_NEAR(back.down_m, -2.0, 1e-6);
  // 50 m off the origin the tangent plane rises 50^2 / 2R = 0.2 mm above the ellipsoid.
  EXPECT_NEAR(f.altitude_msl_m, 5.0 + 2.0 + 31.2 + 2500.0 / (2 * 6.378e6), 2e-5);
  EXPECT_EQ(f.used_prns.size(), 9u);
  m.has_fix = false;
  EXPECT_EQ(rig::devices::gnss_fix_from_measurement(m, frame, 0.0, 0).fix_type,
            gnss::FixType::kNoFix);
}

TEST(FootSwitchEmulator, FiftyHertzAndEveryChangeAtOnce) {
  const auto config =
      rig::devices::FootSwitchBridgeConfig::load(load_model("devices/foot_switch_bridge.yaml"));
  rig::devices::FootSwitchEmulator e(config);
  fsw::Decoder d;
  std::vector<fsw::SwitchReport> periodic, changes;
  std::vector<double> change_times;
  for (int ms = 0; ms < 10'000; ++ms) {
    // Switch 3 toggles every 1.234 s.
    const std::uint8_t s = ((ms / 1234) % 2) ? 0x08 : 0x00;
    for (const auto b : e.update(ms * 1e-3, s)) {
      if (auto r = d.push(b)) {
        (r->reason == fsw::Reason::kChange ? changes : periodic).push_back(*r);
        if (r->reason == fsw::Reason::kChange) change_times.push_back(ms * 1e-3);
      }
    }
  }
  ASSERT_EQ(changes.size(), 8u);  // at 1.234, 2.468, ... 9.872 s
  for (std::size_t i = 0; i < changes.size(); ++i) {
    EXPECT_NEAR(change_times[i], 1.234 * static_cast<double>(i + 1), 1e-9);
    EXPECT_EQ(changes[i].closed(3), i % 2 == 0);
  }
  // 500 periods in 10 s; each change restarts the period, costing at most one report.
  EXPECT_GE(periodic.size(), 500u - 8u);
  EXPECT_LE(periodic.size(), 501u);
  EXPECT_EQ(d.counters().lost_frames, 0u);
}

TEST(FootSwitchEmulator, OnlyWiredSwitchesAreReported) {
  rig::devices::FootSwitchBridgeConfig c;
  c.switch_count = 4;
  rig::devices::FootSwitchEmulator e(c);
  fsw::Decoder d;
  std::optional<fsw::SwitchReport> r;
  for (const auto b : e.update(0.0, 0xFF)) r = d.push(b).value_or(r.value_or(fsw::SwitchReport{}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->switches, 0x0F);
}

TEST(PayloadNodeEmulator, RatesOnSimulatedTime) {
  const auto config =
      rig::devices::PayloadNodeConfig::load(load_model("devices/payload_node.yaml"));
  rig::devices::PayloadNodeEmulator node(config);
  pl::Decoder d(config.ids);
  int status = 0, heartbeats = 0;
  for (int ms = 0; ms < 10'000; ++ms) {
    for (const auto& f : node.update(ms * 1e-3, {})) {
      const auto m = d.push(f);
      ASSERT_TRUE(m);
      status += std::holds_alternative<pl::Status>(*m);
      heartbeats += std::holds_alternative<pl::Heartbeat>(*m);
    }
  }
  EXPECT_EQ(status, 1000);
  EXPECT_EQ(heartbeats, 10);
  EXPECT_EQ(d.counters().lost_status, 0u);
}

TEST(PayloadNodeEmulator, CommandTimeoutAndFreshFlag) {
  const auto config =
      rig::devices::PayloadNodeConfig::load(load_model("devices/payload_node.yaml"));
  rig::devices::PayloadNodeEmulator node(config);
  node.receive(0.0, pl::encode_magnet_command(config.ids, {1, true}));
  EXPECT_TRUE(node.magnet_on());
  rig::devices::PayloadNodeInputs in;
  node.update(0.0, in);
  in.lidar_fresh = true;
  node.update(0.001, in);  // between status frames: the flag is kept for the next one
  in.lidar_fresh = false;
  std::optional<pl::Status> s;
  for (const auto& f : node.update(0.010, in)) {
    if (auto m = pl::decode(config.ids, f); std::holds_alternative<pl::Message>(m)) {
      if (auto* st = std::get_if<pl::Status>(&std::get<pl::Message>(m))) s = *st;
    }
  }
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->lidar_fresh);
  EXPECT_TRUE(s->magnet_on);
  EXPECT_EQ(s->last_command_sequence, 1);
  node.update(config.command_timeout_s - 0.001, in);
  EXPECT_TRUE(node.magnet_on());
  node.update(config.command_timeout_s + 0.001, in);
  EXPECT_FALSE(node.magnet_on());
  EXPECT_EQ(node.counters().command_timeouts, 1u);
  // A frame with a bad value is rejected and does not touch the magnet.
  auto bad = pl::encode_magnet_command(config.ids, {2, true});
  bad.data[1] = 9;
  node.receive(1.0, bad);
  EXPECT_FALSE(node.magnet_on());
  EXPECT_EQ(node.counters().rejected, 1u);
}

TEST(GnssDriver, FiltersBySourceAndTimesOut) {
  auto config = autonomy::drivers::GnssDriverConfig::load(load_model("devices/gnss_receiver.yaml"),
                                                          "/nonexistent");
  config.use_nmea = false;
  std::vector<gnss::GnssFix> got;
  autonomy::drivers::GnssDriver driver(config, [&](const gnss::GnssFix& f) { got.push_back(f); });
  const auto t0 = autonomy::drivers::GnssDriver::Clock::time_point{} + 100s;
  EXPECT_FALSE(driver.receiving(t0));
  driver.on_bytes(rig::devices::GnssReceiverEmulator({}).make_epoch(a_fix()), t0);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].source, gnss::FixSource::kUbx);
  EXPECT_TRUE(driver.receiving(t0 + 900ms));
  EXPECT_FALSE(driver.receiving(t0 + 1100ms));
}

TEST(FootSwitchDriver, ReportsStateAndCountsGarbage) {
  autonomy::drivers::FootSwitchDriver driver(
      autonomy::drivers::FootSwitchDriverConfig::load(load_model("devices/foot_switch_bridge.yaml"),
                                                      "/nonexistent"),
      {});
  const auto t0 = autonomy::drivers::FootSwitchDriver::Clock::time_point{} + 10s;
  const std::uint8_t junk[] = {0x00, 0xA5, 0x07, 0x13};
  driver.on_bytes(junk, t0);
  const auto f = fsw::encode({5, 0b0110'0001, fsw::Reason::kChange});
  driver.on_bytes(f, t0);
  EXPECT_EQ(driver.switches(), 0b0110'0001);
  EXPECT_EQ(driver.closed_count(), 3);
  EXPECT_EQ(driver.counters().bad_length, 1u);
  EXPECT_TRUE(driver.receiving(t0 + 150ms));
  EXPECT_FALSE(driver.receiving(t0 + 250ms));
}

}  // namespace
}  // namespace devices_test
