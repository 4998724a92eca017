// Serial faults on real ptys: the bytes a driver reads from the slave end of a
// transport::VirtualSerialDevice (what the autonomy's SerialPort sees) while
// the schedule's serial faults act on it. Simulated line time from the test.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include "fault_test_support.hpp"
#include "firmware_bridge/transport/serial_port.hpp"

namespace rig::faults {
namespace {

namespace transport = firmware_bridge::transport;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using test::no_heights;
using test::schedule_of;

constexpr std::uint32_t kBaud = 230400;

//! A pty pair with the driver's end opened raw, and a simulated line clock.
struct PtyLine {
  fs::path dir;
  transport::VirtualSerialDevice device;
  int driver_fd = -1;
  transport::ShaperClock::time_point now = transport::ShaperClock::time_point{} + 1s;

  explicit PtyLine(const std::string& name)
      : dir(fs::temp_directory_path() /
            ("hilrig-serial-fault-" + name + "-" + std::to_string(::getpid()))),
        device({.link_path = dir / "fc", .baud_rate = kBaud, .throttle = true, .seed = 42}) {
    open_driver();
  }
  ~PtyLine() {
    if (driver_fd >= 0) ::close(driver_fd);
    fs::remove_all(dir);
  }
  void open_driver() {
    if (driver_fd >= 0) ::close(driver_fd);
    driver_fd = ::open((dir / "fc").c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    ASSERT_GE(driver_fd, 0) << "open " << (dir / "fc") << ": " << std::strerror(errno);
    transport::configure_raw_8n1(driver_fd, kBaud, (dir / "fc").string());
  }
  //! The rig sends `bytes` now and the line runs until they could all have left.
  void send_and_drain(const std::vector<std::uint8_t>& bytes, std::chrono::nanoseconds extra = {}) {
    device.send(bytes, now);
    now += device.shaper(transport::LinkDirection::to_driver).byte_time() *
               static_cast<long>(bytes.size() + 1) +
           extra;
    device.service(now);
  }
  //! Everything the driver can read now.
  std::vector<std::uint8_t> driver_reads() {
    std::vector<std::uint8_t> out;
    std::array<std::uint8_t, 4096> buffer{};
    for (int idle = 0; idle < 3;) {
      const ssize_t n = ::read(driver_fd, buffer.data(), buffer.size());
      if (n > 0) {
        out.insert(out.end(), buffer.begin(), buffer.begin() + n);
        idle = 0;
      } else {
        ++idle;
        ::usleep(2000);  // the pty hands bytes over asynchronously
      }
    }
    return out;
  }
};

std::vector<std::uint8_t> pattern(std::size_t n, std::size_t offset = 0) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>((i + offset) * 7 + 3);
  return v;
}

TEST(SerialFaultsOnAPty, ByteLossLosesTheConfiguredFractionToTheDriverOnly) {
  PtyLine line("loss");
  FaultInjector injector(schedule_of(
      "  - {device: mav1/fc, kind: serial_byte_loss, at_s: 0, probability: 0.1, direction: "
      "to_driver}\n"));
  injector.add_serial("mav1/fc", line.device);
  injector.step(0.0, no_heights());
  std::size_t received = 0;
  constexpr std::size_t kChunks = 50, kChunk = 1000;
  for (std::size_t c = 0; c < kChunks; ++c) {
    line.send_and_drain(pattern(kChunk, c));
    received += line.driver_reads().size();
  }
  const double n = kChunks * kChunk;
  // Binomial: 45 000 expected, sigma = sqrt(n p (1 - p)) = 67; allow 4 sigma.
  EXPECT_NEAR(static_cast<double>(received), 0.9 * n, 4.0 * std::sqrt(n * 0.09));
  EXPECT_EQ(line.device.shaper(transport::LinkDirection::to_driver).stats().bytes_lost,
            kChunks * kChunk - received);
  RecordProperty("received_fraction", std::to_string(received / n));
  // The other direction is untouched.
  const auto up = pattern(500);
  ASSERT_EQ(::write(line.driver_fd, up.data(), up.size()), 500);
  ::usleep(5000);
  std::array<std::uint8_t, 1024> buffer{};
  const std::size_t got = line.device.receive(buffer, line.now, line.now + 100ms);
  EXPECT_EQ(got, 500u);
}

TEST(SerialFaultsOnAPty, CorruptionFlipsOneBitInTheConfiguredFractionOfBytes) {
  PtyLine line("corrupt");
  FaultInjector injector(
      schedule_of("  - {device: mav1/fc, kind: serial_corruption, at_s: 0, probability: 0.02}\n"));
  injector.add_serial("mav1/fc", line.device);
  injector.step(0.0, no_heights());
  std::size_t bytes = 0, corrupted = 0;
  for (std::size_t c = 0; c < 50; ++c) {
    const auto sent = pattern(1000, c);
    line.send_and_drain(sent);
    const auto got = line.driver_reads();
    ASSERT_EQ(got.size(), sent.size()) << "corruption must not lose bytes";
    for (std::size_t i = 0; i < got.size(); ++i) {
      const auto diff = static_cast<unsigned>(got[i] ^ sent[i]);
      if (diff == 0) continue;
      ++corrupted;
      EXPECT_EQ(std::popcount(diff), 1) << "one bit flipped per corrupted byte";
    }
    bytes += got.size();
  }
  const double n = static_cast<double>(bytes);
  EXPECT_NEAR(static_cast<double>(corrupted), 0.02 * n, 4.0 * std::sqrt(n * 0.02 * 0.98));
}

TEST(SerialFaultsOnAPty, LatencyDelaysBothDirectionsByTheConfiguredTime) {
  PtyLine line("latency");
  FaultInjector injector(schedule_of(
      "  - {device: mav1/fc, kind: serial_latency, at_s: 0, duration_s: 10, latency_s: 0.05}\n"));
  injector.add_serial("mav1/fc", line.device);
  injector.step(0.0, no_heights());
  const auto t0 = line.now;
  const auto bytes = pattern(100);
  line.device.send(bytes, t0);
  line.device.service(t0 + 49ms);
  EXPECT_TRUE(line.driver_reads().empty()) << "nothing may arrive before the added latency";
  const auto byte_time = line.device.shaper(transport::LinkDirection::to_driver).byte_time();
  line.device.service(t0 + 50ms + 101 * byte_time);
  EXPECT_EQ(line.driver_reads(), bytes);

  ASSERT_EQ(::write(line.driver_fd, bytes.data(), 10), 10);
  ::usleep(5000);
  std::array<std::uint8_t, 64> buffer{};
  EXPECT_EQ(line.device.receive(buffer, t0 + 1s, t0 + 1s + 49ms), 0u);
  EXPECT_EQ(line.device.receive(buffer, t0 + 1s, t0 + 1s + 50ms + 11 * byte_time), 10u);

  injector.step(10.0, no_heights());  // ended: back to the bare line time
  line.now = t0 + 2s;
  line.send_and_drain(bytes);
  EXPECT_EQ(line.driver_reads(), bytes);
}

TEST(SerialFaultsOnAPty, DisconnectHangsUpTheDriverAndTheLinkComesBackAtTheEnd) {
  PtyLine line("disconnect");
  FaultInjector injector(
      schedule_of("  - {device: mav1/fc, kind: serial_disconnect, at_s: 1.0, duration_s: 1.0}\n"));
  injector.add_serial("mav1/fc", line.device);
  injector.step(0.5, no_heights());
  line.send_and_drain(pattern(10));
  EXPECT_EQ(line.driver_reads().size(), 10u);

  injector.step(1.0, no_heights());
  EXPECT_FALSE(line.device.connected());
  pollfd p{line.driver_fd, POLLIN, 0};
  ASSERT_EQ(::poll(&p, 1, 100), 1);
  EXPECT_TRUE(p.revents & POLLHUP) << "the driver sees a hang-up";
  line.send_and_drain(pattern(10));  // a dead line carries nothing
  std::array<std::uint8_t, 16> buffer{};
  EXPECT_LE(::read(line.driver_fd, buffer.data(), buffer.size()), 0);

  injector.step(2.0, no_heights());
  ASSERT_TRUE(line.device.connected());
  EXPECT_EQ(fs::read_symlink(line.dir / "fc").string(), line.device.slave_path());
  line.open_driver();  // the driver's SerialPort reopens the same path
  line.send_and_drain(pattern(20));
  EXPECT_EQ(line.driver_reads(), pattern(20));
  EXPECT_EQ(line.device.stats().disconnects, 1u);
}

}  // namespace
}  // namespace rig::faults
