// The real gpsd reads the emulated receiver on a pty: gpspipe -w must show
// TPV reports in 3D mode whose latitude and longitude are within 0.1 m of what
// the emulator sent for the same epoch.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "firmware_bridge/gnss/geodetic.hpp"
#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "harness.hpp"
#include "rig/devices/gnss_receiver_emulator.hpp"

namespace devices_test {
namespace {

namespace gnss = firmware_bridge::gnss;
namespace transport = firmware_bridge::transport;

//! "2026-12-12T15:51:16.400Z" to ns since the Unix epoch; -1 if it does not parse.
std::int64_t parse_iso_time_ns(const std::string& s) {
  gnss::UtcFields f;
  double sec = 0.0;
  if (std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%lfZ", &f.year, &f.month, &f.day, &f.hour, &f.minute,
                  &sec) != 6) {
    return -1;
  }
  f.second = static_cast<int>(sec);
  f.nanosecond = std::llround((sec - f.second) * 1000.0) * 1'000'000;
  return gnss::unix_ns_from_utc_fields(f);
}

//! The emulated receiver on a pty, streaming from its own thread at its rate.
class ReceiverOnPty {
 public:
  ReceiverOnPty(const fs::path& link, rig::devices::GnssReceiverConfig config)
      : emulator_(config),
        device_({.link_path = link, .baud_rate = config.baud_rate, .throttle = true}),
        thread_([this] { run(); }) {}
  ~ReceiverOnPty() {
    stop_ = true;
    thread_.join();
  }
  //! The fix sent for the epoch at `utc_ns`, if any.
  std::optional<gnss::GnssFix> sent_at(std::int64_t utc_ns) {
    std::lock_guard lock(mutex_);
    const auto it = sent_.find(utc_ns);
    if (it == sent_.end()) return std::nullopt;
    return it->second;
  }
  std::size_t sent_count() {
    std::lock_guard lock(mutex_);
    return sent_.size();
  }
  //! From now on the receiver has (or has lost) its fix: the GNSS outage fault.
  void set_fix(bool has_fix) { has_fix_ = has_fix; }

 private:
  void run() {
    transport::EventLoop loop;
    device_.attach(loop, [](std::span<const std::uint8_t>) {});  // gpsd -b writes nothing
    const auto period = std::chrono::milliseconds(std::lround(1000.0 / emulator_.config().rate_hz));
    loop.add_periodic_timer(period, [&] { send_epoch(); });
    while (!stop_) loop.run_once(20ms);
    device_.detach();
  }

  void send_epoch() {
    // Epoch k at t0 + k periods, t0 on the rate's grid of UTC: every epoch has its
    // own time, whatever the timer's jitter.
    const std::int64_t grid =
        1'000'000'000LL / static_cast<std::int64_t>(emulator_.config().rate_hz);
    if (!t0_ns_) {
      const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count();
      t0_ns_ = now_ns - now_ns % grid;
    }
    gnss::GnssFix f;
    f.fix_type = has_fix_ ? gnss::FixType::kFix3D : gnss::FixType::kNoFix;
    f.utc_time_ns = *t0_ns_ + count_ * grid;
    f.time_valid = true;
    // Moving north-east at about 4 m/s from the MBZIRC arena, so every epoch differs.
    const double k = static_cast<double>(count_++);
    f.latitude_deg = 24.4230567 + 0.8 / 111000.0 * k;
    f.longitude_deg = 54.4346789 + 0.8 / 101000.0 * k;
    f.altitude_msl_m = 12.3;
    f.geoid_separation_m = -31.2;
    f.vel_north_m_s = 4.0;
    f.vel_east_m_s = 4.0;
    f.satellites_used = 11;
    f.hdop = 0.8;
    f.vdop = 1.3;
    f.pdop = 1.5;
    f.horizontal_accuracy_m = 2.0;
    f.vertical_accuracy_m = 3.0;
    for (std::uint16_t p = 1; p <= 11; ++p) {
      f.used_prns.push_back(p);
      f.in_view.push_back({p, static_cast<std::int16_t>(10 + 7 * p),
                           static_cast<std::uint16_t>(30 * p), static_cast<std::int16_t>(30 + p)});
    }
    {
      std::lock_guard lock(mutex_);
      sent_[f.utc_time_ns] = f;
    }
    device_.send(emulator_.make_epoch(f), transport::ShaperClock::now());
  }

  rig::devices::GnssReceiverEmulator emulator_;
  transport::VirtualSerialDevice device_;
  std::mutex mutex_;
  std::map<std::int64_t, gnss::GnssFix> sent_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> has_fix_{true};
  int count_ = 0;
  std::optional<std::int64_t> t0_ns_;
  std::thread thread_;  // last: starts after everything it uses exists
};

struct GpsdCase {
  const char* name;
  bool nmea;
  bool ubx;
};

class Gpsd : public ::testing::TestWithParam<GpsdCase> {};

// gpsd reads each of our encoders on its own and both interleaved, as a u-blox sends them.
INSTANTIATE_TEST_SUITE_P(Outputs, Gpsd,
                         ::testing::Values(GpsdCase{"NmeaAndUbx", true, true},
                                           GpsdCase{"NmeaOnly", true, false},
                                           GpsdCase{"UbxOnly", false, true}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST_P(Gpsd, GpsdReadsTheEmulatedReceiverTpvMode3WithinTenCentimetresThenTheOutage) {
  const std::string gpsd = find_program("gpsd");
  const std::string gpspipe = find_program("gpspipe");
  if (gpsd.empty() || gpspipe.empty()) {
    GTEST_SKIP() << "gpsd or gpspipe not installed (Debian packages gpsd, gpsd-clients); "
                    "scripts/setup installs them";
  }
  const auto dir = scratch_dir(std::string("gpsd-") + GetParam().name);
  auto config = rig::devices::GnssReceiverConfig::load(load_model("devices/gnss_receiver.yaml"));
  config.output_nmea = GetParam().nmea;
  config.output_ubx = GetParam().ubx;
  ReceiverOnPty receiver(dir / "gnss", config);

  const std::uint16_t port = free_port(SOCK_STREAM);
  ChildProcess daemon({gpsd, "-N", "-n", "-b", "-s", std::to_string(config.baud_rate), "-F",
                       (dir / "gpsd.sock").string(), "-S", std::to_string(port),
                       (dir / "gnss").string()});
  ASSERT_TRUE(daemon.started()) << gpsd;

  // gpspipe -w prints gpsd's JSON reports. After eight 3D fixes the receiver loses
  // its fix (the GNSS outage fault); we read on until gpsd reports that too.
  const std::string cmd =
      "timeout 40 " + gpspipe + " -w 127.0.0.1:" + std::to_string(port) + " 2>&1";
  std::this_thread::sleep_for(500ms);  // let gpsd bind its port
  FILE* pipe = ::popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::vector<std::string> lines;
  int tpv3 = 0, matched = 0, nofix_after_outage = 0, last_mode = -1;
  bool outage = false;
  double worst_m = 0.0;
  char buf[4096];
  while (lines.size() < 600 && nofix_after_outage < 2 && std::fgets(buf, sizeof buf, pipe)) {
    lines.emplace_back(buf);
    const auto j = nlohmann::json::parse(lines.back(), nullptr, false);
    if (j.is_discarded() || j.value("class", "") != "TPV") continue;
    last_mode = j.value("mode", 0);
    if (outage && last_mode <= 1) ++nofix_after_outage;
    if (last_mode != 3) continue;
    if (++tpv3 == 8) {
      receiver.set_fix(false);
      outage = true;
    }
    if (!j.contains("time") || !j.contains("lat") || !j.contains("lon")) continue;
    const auto sent = receiver.sent_at(parse_iso_time_ns(j["time"].get<std::string>()));
    if (!sent) continue;
    EXPECT_EQ(sent->fix_type, gnss::FixType::kFix3D) << lines.back();
    const gnss::LocalTangentFrame frame({sent->latitude_deg, sent->longitude_deg, 0.0});
    const gnss::Ned d = frame.to_ned({j["lat"].get<double>(), j["lon"].get<double>(), 0.0});
    const double err_m = std::hypot(d.north_m, d.east_m);
    worst_m = std::max(worst_m, err_m);
    EXPECT_LT(err_m, 0.1) << lines.back();
    ++matched;
  }
  ::pclose(pipe);  // gpspipe ends on its next write (SIGPIPE) or at the timeout
  ASSERT_TRUE(daemon.running()) << "gpsd exited early";
  daemon.stop();

  std::string transcript;
  for (const auto& l : lines) transcript += l;
  EXPECT_GE(tpv3, 5) << "gpspipe output:\n" << transcript;
  EXPECT_GE(matched, 5) << "TPVs whose time matches a sent epoch; gpspipe output:\n" << transcript;
  EXPECT_TRUE(outage) << transcript;
  EXPECT_GE(nofix_after_outage, 2) << "gpsd reported no loss of fix after the outage:\n"
                                   << transcript;
  EXPECT_LE(last_mode, 1) << transcript;
  RecordProperty("tpv_mode3", tpv3);
  RecordProperty("worst_error_mm", static_cast<int>(worst_m * 1000));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace devices_test
