// The real basestation program against the rig's emulated GNSS receiver on a
// real pty: the receiver reports the surveyed position plus a known offset,
// with garbage bytes between the epochs; the broadcasts that reach a UDP socket
// must go from surveying to correcting with that offset, one per second of
// GNSS time, with the configured field. Also: --help, and exit code 2 naming
// file, line and key on a bad configuration.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "firmware_bridge/gnss/geodetic.hpp"
#include "firmware_bridge/telemetry/gnss_correction.hpp"
#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"
#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "rig/devices/gnss_receiver_emulator.hpp"
#include "rig/supervisor/child_process.hpp"

namespace {

namespace fs = std::filesystem;
namespace gnss = firmware_bridge::gnss;
namespace telemetry = firmware_bridge::telemetry;
namespace transport = firmware_bridge::transport;
using namespace std::chrono_literals;
using rig::supervisor::ChildProcess;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
const fs::path kBinary = fs::path(HILRIG_TEST_BINARY_DIR) / "bin/basestation";
const gnss::Geodetic kSurveyed{24.4534, 54.3768, 6.5};

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig-bs-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string config_text(const fs::path& gnss_link, std::uint16_t port) {
  std::ostringstream y;
  y.precision(12);
  y << "station: base\n"
    << "models: " << (kSource / "models").string() << "\n"
    << "gnss: {device: " << gnss_link.string() << ", baud: 115200, messages: ubx}\n"
    << "surveyed: {latitude_deg: " << kSurveyed.latitude_deg
    << ", longitude_deg: " << kSurveyed.longitude_deg << ", height_m: " << kSurveyed.height_m
    << "}\n"
    << "field: {latitude_deg: 24.4539, longitude_deg: 54.3773, height_m: 5, x_bearing_deg: 90}\n"
    << "corrections: udp:127.0.0.1:" << port << "\n";
  return y.str();
}

int run_to_exit(const std::vector<std::string>& argv, const fs::path& log) {
  ChildProcess child({.name = "basestation", .argv = argv, .log_path = log});
  const auto status = child.wait_for(10s);
  return status && status->exited ? status->code : -1;
}

TEST(BasestationProcess, BroadcastsTheKnownOffsetOfItsReceiver) {
  const fs::path dir = fresh_dir("offset");
  const auto receiver_config =
      rig::devices::GnssReceiverConfig::load(firmware_bridge::params::ParameterNode::load_file(
          kSource / "models/devices/gnss_receiver.yaml"));
  rig::devices::GnssReceiverEmulator emulator(receiver_config);
  transport::VirtualSerialDevice line({.link_path = dir / "gnss",
                                       .baud_rate = receiver_config.baud_rate,
                                       .throttle = true,
                                       .seed = 3});
  transport::EventLoop loop;
  line.attach(loop, [](std::span<const std::uint8_t>) {});
  transport::UdpEndpoint listener;
  const fs::path config = dir / "base.yaml";
  std::ofstream(config) << config_text(dir / "gnss", listener.local_address().port);
  ChildProcess station({.name = "basestation",
                        .argv = {kBinary.string(), "--config", config.string(), "--verbose"},
                        .log_path = dir / "basestation.log"});

  // The receiver sees the surveyed antenna displaced by the shared error.
  const Eigen::Vector3d offset_ned_m(2.5, -1.25, 0.75);
  const gnss::Geodetic shown = gnss::LocalTangentFrame(kSurveyed).to_geodetic(
      {offset_ned_m.x(), offset_ned_m.y(), offset_ned_m.z()});
  const std::int64_t t0_ns = 1'489'838'400'000'000'000LL;
  std::mt19937_64 rng(9);
  std::vector<telemetry::GnssCorrectionMessage> got;
  std::uint64_t malformed = 0;
  const int epochs = 26;               // 5.2 s of GNSS time: broadcasts at 0, 1, ..., 5 s
  std::this_thread::sleep_for(300ms);  // the station opens its port
  for (int k = 0; k < epochs; ++k) {
    gnss::GnssFix fix;
    fix.fix_type = gnss::FixType::kFix3D;
    fix.latitude_deg = shown.latitude_deg;
    fix.longitude_deg = shown.longitude_deg;
    fix.geoid_separation_m = -33.0;
    fix.altitude_msl_m = shown.height_m - fix.geoid_separation_m;
    fix.satellites_used = 12;
    fix.hdop = 0.8;
    fix.vdop = 1.3;
    fix.pdop = 1.5;
    fix.utc_time_ns = t0_ns + k * 200'000'000LL;
    fix.time_valid = true;
    line.send(emulator.make_epoch(fix), transport::ShaperClock::now());
    std::vector<std::uint8_t> junk(40);  // garbage on the line, e.g. a loose connector
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    if (k % 3 == 1) line.send(junk, transport::ShaperClock::now());
    const auto until = transport::Clock::now() + 200ms;
    while (transport::Clock::now() < until) {
      loop.run_once(5ms);
      std::array<std::uint8_t, 2048> buffer{};
      while (const auto n = listener.receive(buffer)) {
        const auto m = telemetry::decode_gnss_correction(std::span(buffer.data(), *n));
        if (m) {
          got.push_back(*m);
        } else {
          ++malformed;
        }
      }
    }
  }
  station.request_stop();
  const auto exit = station.wait_for(5s);
  line.detach();
  ASSERT_TRUE(exit);
  EXPECT_TRUE(exit->exited && exit->code == 0) << exit->describe();
  const std::string log = read_text(dir / "basestation.log");
  EXPECT_EQ(malformed, 0u);
  ASSERT_EQ(got.size(), 6u) << log;
  for (std::size_t i = 0; i < got.size(); ++i) {
    const auto& m = got[i];
    EXPECT_EQ(m.seq, i);
    EXPECT_EQ(m.station, "base");
    EXPECT_NEAR(m.t_utc_s, t0_ns * 1e-9 + static_cast<double>(i), 1e-6);  // one per GNSS second
    EXPECT_DOUBLE_EQ(m.field.latitude_deg, 24.4539);
    EXPECT_DOUBLE_EQ(m.field.x_bearing_deg, 90.0);
    EXPECT_NEAR(m.surveyed.latitude_deg, kSurveyed.latitude_deg, 1e-12);
  }
  // The first broadcast comes with the first fix: still surveying (5 fixes needed).
  EXPECT_EQ(got[0].status, telemetry::CorrectionStatus::surveying);
  EXPECT_FALSE(got[0].offset_ned_m);
  for (std::size_t i = 1; i < got.size(); ++i) {
    ASSERT_EQ(got[i].status, telemetry::CorrectionStatus::correcting) << i << "\n" << log;
    const auto& o = *got[i].offset_ned_m;
    // NAV-PVT carries 1e-7 deg (1.1 cm) and millimetre heights.
    EXPECT_NEAR(o[0], offset_ned_m.x(), 0.02) << i;
    EXPECT_NEAR(o[1], offset_ned_m.y(), 0.02) << i;
    EXPECT_NEAR(o[2], offset_ned_m.z(), 0.005) << i;
  }
  EXPECT_EQ(got.back().fixes, 10u);
  // The garbage was counted, not fatal.
  EXPECT_THAT(log, ::testing::HasSubstr("status surveying -> correcting"));
  EXPECT_THAT(log, ::testing::ContainsRegex("([1-9][0-9]* bad)|([1-9][0-9]* stray)"));
  fs::remove_all(dir);
}

TEST(BasestationProcess, HelpAndBadConfiguration) {
  const fs::path dir = fresh_dir("config");
  EXPECT_EQ(run_to_exit({kBinary.string(), "--help"}, dir / "help.log"), 0);
  EXPECT_THAT(read_text(dir / "help.log"), ::testing::HasSubstr("--corrections"));
  std::string text = config_text(dir / "gnss", 14560);
  text.replace(text.find("corrections:"), 12, "correction:");
  std::ofstream(dir / "bad.yaml") << text;
  EXPECT_EQ(
      run_to_exit({kBinary.string(), "--config", (dir / "bad.yaml").string()}, dir / "bad.log"), 2);
  EXPECT_THAT(read_text(dir / "bad.log"),
              ::testing::HasSubstr((dir / "bad.yaml").string() + ":6: correction: expected one of "
                                                                 "the keys"));
  std::ofstream(dir / "bad2.yaml") << config_text(dir / "gnss", 0);
  EXPECT_EQ(
      run_to_exit({kBinary.string(), "--config", (dir / "bad2.yaml").string()}, dir / "bad2.log"),
      2);
  EXPECT_THAT(read_text(dir / "bad2.log"),
              ::testing::HasSubstr("bad2.yaml: corrections: device address 'udp:127.0.0.1:0'"));
  fs::remove_all(dir);
}

}  // namespace
