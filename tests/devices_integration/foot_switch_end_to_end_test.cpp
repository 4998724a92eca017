// Emulated foot-switch bridge -> pty -> autonomy's FootSwitchDriver: the 50 Hz
// reports, every change, corruption counted, and the silence timeout.
#include <gtest/gtest.h>

#include <set>
#include <tuple>

#include "autonomy/drivers/foot_switch_driver.hpp"
#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "harness.hpp"
#include "rig/devices/foot_switch_emulator.hpp"

namespace devices_test {
namespace {

namespace fsw = firmware_bridge::footswitch;
namespace transport = firmware_bridge::transport;
using autonomy::drivers::FootSwitchDriver;
using autonomy::drivers::FootSwitchDriverConfig;

TEST(FootSwitchEndToEnd, TouchdownSequenceArrivesInOrderWithEveryChange) {
  const auto dir = scratch_dir("footswitch");
  const auto config =
      rig::devices::FootSwitchBridgeConfig::load(load_model("devices/foot_switch_bridge.yaml"));
  rig::devices::FootSwitchEmulator emulator(config);
  transport::EventLoop loop;
  transport::VirtualSerialDevice device(
      {.link_path = dir / "feet", .baud_rate = config.baud_rate, .throttle = true});
  device.attach(loop, [](std::span<const std::uint8_t>) {});
  std::vector<fsw::SwitchReport> got;
  FootSwitchDriver driver(
      FootSwitchDriverConfig::load(load_model("devices/foot_switch_bridge.yaml"),
                                   (dir / "feet").string()),
      [&](const fsw::SwitchReport& r) { got.push_back(r); });
  driver.attach(loop);
  run_until(
      loop, [] { return false; }, 50ms);  // the driver has the port open

  // A touchdown on the moving platform: feet close one after another, one bounces.
  const std::vector<std::pair<double, std::uint8_t>> script = {
      {0.00, 0x00}, {0.50, 0x01}, {0.52, 0x03}, {0.53, 0x01},
      {0.55, 0x0F}, {0.60, 0x3F}, {0.61, 0xFF}, {1.00, 0xFF}};
  const auto start = transport::Clock::now();
  std::size_t next = 0;
  std::uint8_t state = 0;
  int sent_frames = 0;
  // Run 1 s of real time, the emulator on a 1 ms tick.
  while (transport::Clock::now() - start < 1s) {
    const double t = std::chrono::duration<double>(transport::Clock::now() - start).count();
    while (next < script.size() && script[next].first <= t) state = script[next++].second;
    const auto bytes = emulator.update(t, state);
    sent_frames += static_cast<int>(bytes.size() / fsw::kFrameSize);
    if (!bytes.empty()) device.send(bytes, transport::ShaperClock::now());
    loop.run_once(1ms);
  }
  run_until(
      loop, [&] { return got.size() >= static_cast<std::size_t>(sent_frames); }, 2s);
  driver.detach();
  device.detach();

  ASSERT_EQ(got.size(), static_cast<std::size_t>(sent_frames));
  EXPECT_EQ(driver.counters().lost_frames, 0u);
  EXPECT_EQ(driver.counters().bad_checksum, 0u);
  std::vector<std::uint8_t> changes;
  int periodic = 0;
  for (const auto& r : got) {
    if (r.reason == fsw::Reason::kChange) changes.push_back(r.switches);
    periodic += r.reason == fsw::Reason::kPeriodic;
  }
  EXPECT_EQ(changes, (std::vector<std::uint8_t>{0x01, 0x03, 0x01, 0x0F, 0x3F, 0xFF}));
  // 50 Hz over 1 s, less the periods restarted by the six changes.
  EXPECT_GE(periodic, 40);
  EXPECT_LE(periodic, 52);
  EXPECT_EQ(driver.switches(), 0xFF);
  EXPECT_EQ(driver.closed_count(), 8);
  EXPECT_FALSE(driver.receiving(transport::Clock::now() + 1s));
  fs::remove_all(dir);
}

TEST(FootSwitchEndToEnd, ByteLossAndCorruptionAreCountedNotFatal) {
  const auto dir = scratch_dir("footswitch-faults");
  const auto config =
      rig::devices::FootSwitchBridgeConfig::load(load_model("devices/foot_switch_bridge.yaml"));
  rig::devices::FootSwitchEmulator emulator(config);
  transport::EventLoop loop;
  transport::VirtualSerialDevice device(
      {.link_path = dir / "feet", .baud_rate = config.baud_rate, .throttle = false, .seed = 3});
  device.set_faults(transport::LinkDirection::to_driver,
                    {.byte_loss_probability = 0.01, .byte_corruption_probability = 0.01});
  device.attach(loop, [](std::span<const std::uint8_t>) {});
  std::vector<fsw::SwitchReport> got;
  FootSwitchDriver driver(
      FootSwitchDriverConfig::load(load_model("devices/foot_switch_bridge.yaml"),
                                   (dir / "feet").string()),
      [&](const fsw::SwitchReport& r) { got.push_back(r); });
  driver.attach(loop);
  run_until(
      loop, [] { return false; }, 50ms);
  // What was sent, decoded before the line: the truth the driver's reports must be among.
  fsw::Decoder clean;
  std::set<std::tuple<int, int, int>> sent_reports;
  std::size_t frames = 0;
  for (int k = 0; k < 2000; ++k) {
    const auto bytes = emulator.update(k * 0.02, static_cast<std::uint8_t>(k / 100));
    for (const auto byte : bytes) {
      if (const auto r = clean.push(byte)) {
        sent_reports.insert({r->sequence, r->switches, static_cast<int>(r->reason)});
        ++frames;
      }
    }
    device.send(bytes, transport::ShaperClock::now());
    if (k % 50 == 0) loop.run_once(1ms);
  }
  run_until(
      loop, [&] { return device.next_deadline() == std::nullopt; }, 5s);
  run_until(
      loop, [] { return false; }, 100ms);
  driver.detach();
  device.detach();
  const auto& c = driver.counters();
  // About 12 % of 6-byte frames lose or corrupt a byte.
  EXPECT_GT(got.size(), frames * 8 / 10);
  EXPECT_LT(got.size(), frames);
  EXPECT_GT(c.bad_checksum + c.bad_length, 50u);
  EXPECT_GT(c.lost_frames, 100u);
  // CRC-8 catches every single-bit error: each report that arrived is one that was sent.
  for (const auto& r : got) {
    EXPECT_TRUE(sent_reports.count({r.sequence, r.switches, static_cast<int>(r.reason)}))
        << int(r.sequence) << " " << int(r.switches);
  }
  fs::remove_all(dir);
}

TEST(FootSwitchEndToEnd, DriverSurvivesTheBridgeBeingUnpluggedAndComesBack) {
  const auto dir = scratch_dir("footswitch-unplug");
  const auto config =
      rig::devices::FootSwitchBridgeConfig::load(load_model("devices/foot_switch_bridge.yaml"));
  rig::devices::FootSwitchEmulator emulator(config);
  transport::EventLoop loop;
  transport::VirtualSerialDevice device(
      {.link_path = dir / "feet", .baud_rate = config.baud_rate, .throttle = true});
  device.attach(loop, [](std::span<const std::uint8_t>) {});
  std::vector<fsw::SwitchReport> got;
  FootSwitchDriver driver(
      FootSwitchDriverConfig::load(load_model("devices/foot_switch_bridge.yaml"),
                                   (dir / "feet").string()),
      [&](const fsw::SwitchReport& r) { got.push_back(r); });
  driver.attach(loop);
  const auto start = transport::Clock::now();
  auto pump = [&](std::chrono::milliseconds d, std::uint8_t switches) {
    const auto end = transport::Clock::now() + d;
    while (transport::Clock::now() < end) {
      const double t = std::chrono::duration<double>(transport::Clock::now() - start).count();
      const auto bytes = emulator.update(t, switches);
      if (!bytes.empty() && device.connected()) device.send(bytes, transport::ShaperClock::now());
      loop.run_once(1ms);
    }
  };
  pump(300ms, 0x00);
  const std::size_t before = got.size();
  EXPECT_GT(before, 5u);
  device.disconnect();  // the USB cable is pulled
  pump(300ms, 0x00);
  EXPECT_FALSE(driver.receiving(transport::Clock::now()));
  device.reconnect();  // plugged back in: a new pty behind the same path
  pump(600ms, 0x0F);
  driver.detach();
  device.detach();
  EXPECT_GE(driver.port_stats().hangups, 1u);
  EXPECT_GE(driver.port_stats().reopens, 1u);
  EXPECT_GT(got.size(), before + 5);
  EXPECT_EQ(driver.switches(), 0x0F);
  EXPECT_TRUE(driver.receiving(transport::Clock::now()));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace devices_test
