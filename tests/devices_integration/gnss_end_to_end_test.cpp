// Emulated GNSS receiver -> pty -> autonomy's GnssDriver: every epoch arrives
// as a typed fix equal (to wire precision) to the fix that was sent; with
// corruption injected on the line, bad sentences and frames are counted and
// the driver keeps producing good fixes.
#include <gtest/gtest.h>

#include "autonomy/drivers/gnss_driver.hpp"
#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "harness.hpp"
#include "rig/devices/gnss_receiver_emulator.hpp"

namespace devices_test {
namespace {

namespace gnss = firmware_bridge::gnss;
namespace transport = firmware_bridge::transport;
using autonomy::drivers::GnssDriver;
using autonomy::drivers::GnssDriverConfig;

gnss::GnssFix fix_for_epoch(int k) {
  gnss::GnssFix f;
  f.fix_type = gnss::FixType::kFix3D;
  f.latitude_deg = 24.4230567 + 1e-6 * k;
  f.longitude_deg = 54.4346789 - 1e-6 * k;
  f.altitude_msl_m = 10.0 + 0.1 * k;
  f.vel_north_m_s = 1.0;
  f.vel_east_m_s = -2.0;
  f.satellites_used = 10;
  f.hdop = 0.9;
  f.vdop = 1.4;
  f.pdop = 1.66;
  f.utc_time_ns = 1'489'838'400'000'000'000LL + k * 200'000'000LL;
  f.time_valid = true;
  return f;
}

struct Rig {
  explicit Rig(const std::string& name)
      : dir(scratch_dir(name)),
        config(rig::devices::GnssReceiverConfig::load(load_model("devices/gnss_receiver.yaml"))),
        emulator(config),
        device({.link_path = dir / "gnss",
                .baud_rate = config.baud_rate,
                .throttle = true,
                .seed = 5}) {
    device.attach(loop, [](std::span<const std::uint8_t>) {});
  }
  ~Rig() {
    device.detach();
    fs::remove_all(dir);
  }
  fs::path dir;
  rig::devices::GnssReceiverConfig config;
  rig::devices::GnssReceiverEmulator emulator;
  transport::EventLoop loop;
  transport::VirtualSerialDevice device;
};

TEST(GnssEndToEnd, EveryEpochArrivesAsOneNmeaAndOneUbxFix) {
  Rig rig("gnss-e2e");
  std::vector<gnss::GnssFix> got;
  GnssDriver driver(
      GnssDriverConfig::load(load_model("devices/gnss_receiver.yaml"), (rig.dir / "gnss").string()),
      [&](const gnss::GnssFix& f) { got.push_back(f); });
  driver.attach(rig.loop);
  const int epochs = 10;
  double t_s = 0.0;
  int sent = 0;
  // Simulated time drives the emulator's rate limiter; run the loop in between.
  while (sent < epochs) {
    if (auto bytes = rig.emulator.update(t_s, fix_for_epoch(sent))) {
      rig.device.send(*bytes, transport::ShaperClock::now());
      ++sent;
    }
    t_s += 0.05;
    rig.loop.run_once(1ms);
  }
  EXPECT_EQ(rig.emulator.epochs(), static_cast<std::uint64_t>(epochs));
  run_until(
      rig.loop, [&] { return got.size() >= 2 * epochs; }, 5s);
  driver.detach();
  ASSERT_EQ(got.size(), static_cast<std::size_t>(2 * epochs));
  for (int k = 0; k < epochs; ++k) {
    const auto want = fix_for_epoch(k);
    for (const auto& f : {got[2 * k], got[2 * k + 1]}) {
      EXPECT_EQ(f.fix_type, gnss::FixType::kFix3D);
      EXPECT_EQ(f.utc_time_ns, want.utc_time_ns);
      EXPECT_NEAR(f.latitude_deg, want.latitude_deg, 1e-7);
      EXPECT_NEAR(f.longitude_deg, want.longitude_deg, 1e-7);
      EXPECT_NEAR(f.altitude_msl_m, want.altitude_msl_m, 1e-3);
      EXPECT_NEAR(f.vel_east_m_s, want.vel_east_m_s, 2e-3);
      EXPECT_EQ(f.satellites_used, 10);
    }
    EXPECT_EQ(got[2 * k].source, gnss::FixSource::kNmea);
    EXPECT_EQ(got[2 * k + 1].source, gnss::FixSource::kUbx);
  }
  EXPECT_EQ(driver.counters().bad(), 0u);
  EXPECT_TRUE(driver.receiving(transport::Clock::now()));
}

TEST(GnssEndToEnd, LineCorruptionIsCountedAndSurvived) {
  Rig rig("gnss-corrupt");
  rig.device.set_faults(transport::LinkDirection::to_driver,
                        {.byte_corruption_probability = 0.002});
  std::vector<gnss::GnssFix> got;
  GnssDriver driver(
      GnssDriverConfig::load(load_model("devices/gnss_receiver.yaml"), (rig.dir / "gnss").string()),
      [&](const gnss::GnssFix& f) { got.push_back(f); });
  driver.attach(rig.loop);
  const int epochs = 40;  // about 28000 bytes: some 56 corrupted bytes
  for (int k = 0; k < epochs; ++k) {
    rig.device.send(rig.emulator.make_epoch(fix_for_epoch(k)), transport::ShaperClock::now());
    rig.loop.run_once(1ms);
  }
  run_until(
      rig.loop, [&] { return rig.device.next_deadline() == std::nullopt; }, 10s);
  run_until(
      rig.loop, [] { return false; }, 200ms);
  driver.detach();
  const auto& c = driver.counters();
  EXPECT_GT(rig.device.shaper(transport::LinkDirection::to_driver).stats().bytes_corrupted, 10u);
  EXPECT_GT(c.bad(), 5u);
  // Most epochs still arrive (two fixes each when intact), and since one flipped bit
  // always changes both the NMEA XOR and the UBX Fletcher sum, none that arrives is wrong.
  EXPECT_GT(got.size(), static_cast<std::size_t>(epochs));
  for (const auto& f : got) {
    if (!f.time_valid) {  // an epoch whose RMC was lost: GGA has no date
      EXPECT_GE(f.latitude_deg, fix_for_epoch(0).latitude_deg - 1e-7);
      EXPECT_LE(f.latitude_deg, fix_for_epoch(epochs - 1).latitude_deg + 1e-7);
      continue;
    }
    const int k = static_cast<int>((f.utc_time_ns - fix_for_epoch(0).utc_time_ns) / 200'000'000LL);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, epochs);
    EXPECT_NEAR(f.latitude_deg, fix_for_epoch(k).latitude_deg, 1e-7);
  }
}

}  // namespace
}  // namespace devices_test
