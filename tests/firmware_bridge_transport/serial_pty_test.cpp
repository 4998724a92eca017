// The rig's virtual serial devices and the autonomy's SerialPort over real ptys.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <numeric>
#include <thread>

#include "firmware_bridge/transport/event_loop.hpp"
#include "firmware_bridge/transport/serial_port.hpp"
#include "firmware_bridge/transport/virtual_serial_device.hpp"

namespace firmware_bridge::transport {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

fs::path scratch_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig-" + name + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

void run_until(EventLoop& loop, const std::function<bool()>& done, Clock::duration limit) {
  const auto end = Clock::now() + limit;
  while (!done() && Clock::now() < end) loop.run_once(5ms);
}

std::vector<std::uint8_t> pattern(std::size_t n) {
  std::vector<std::uint8_t> data(n);
  std::iota(data.begin(), data.end(), 0);  // wraps through every byte value
  return data;
}

TEST(VirtualSerial, RoundTripBothDirectionsThroughTheSymlink) {
  const auto dir = scratch_dir("roundtrip");
  EventLoop loop;
  VirtualSerialDevice device(
      {.link_path = dir / "devices/mav1/fc", .baud_rate = 230400, .throttle = false});
  EXPECT_TRUE(fs::is_symlink(dir / "devices/mav1/fc"));
  EXPECT_EQ(fs::read_symlink(dir / "devices/mav1/fc"), device.slave_path());

  std::vector<std::uint8_t> at_device;
  device.attach(loop, [&](std::span<const std::uint8_t> b) {
    at_device.insert(at_device.end(), b.begin(), b.end());
  });

  SerialPort port({.path = (dir / "devices/mav1/fc").string(), .baud_rate = 230400});
  port.open();
  std::vector<std::uint8_t> at_driver;
  port.attach(loop, [&](std::span<const std::uint8_t> b) {
    at_driver.insert(at_driver.end(), b.begin(), b.end());
  });

  const auto to_driver = pattern(3000);  // every byte value, including 0x0A, 0x0D, 0x03, 0x11
  const auto from_driver = pattern(2000);
  device.send(to_driver, ShaperClock::now());
  ASSERT_TRUE(port.write(from_driver));
  run_until(
      loop,
      [&] {
        return at_driver.size() >= to_driver.size() && at_device.size() >= from_driver.size();
      },
      5s);
  EXPECT_EQ(at_driver, to_driver);  // raw: no echo, no CR/LF translation, no flow control
  EXPECT_EQ(at_device, from_driver);
  port.detach();
  device.detach();
  fs::remove_all(dir);
}

TEST(VirtualSerial, ThrottledAt230400BaudCarriesAbout23040BytesPerSecond) {
  const auto dir = scratch_dir("throttle");
  EventLoop loop;
  VirtualSerialDevice device({.link_path = dir / "fc", .baud_rate = 230400, .throttle = true});
  device.attach(loop, [](std::span<const std::uint8_t>) {});
  SerialPort port({.path = (dir / "fc").string(), .baud_rate = 230400});
  port.open();
  std::size_t received = 0;
  Clock::time_point first{}, last{};
  port.attach(loop, [&](std::span<const std::uint8_t> b) {
    if (received == 0) first = Clock::now();
    received += b.size();
    last = Clock::now();
  });
  // 1.5 s of line time, written in bursts like a device would.
  const std::size_t total = 34560;
  const auto start = ShaperClock::now();
  for (std::size_t sent = 0; sent < total; sent += 3456) device.send(pattern(3456), start);
  run_until(
      loop, [&] { return received >= total; }, 10s);
  ASSERT_EQ(received, total);
  // The first byte arrives one byte time after the start; measure the rest.
  const double seconds = std::chrono::duration<double>(last - start).count();
  const double rate = static_cast<double>(total) / seconds;
  RecordProperty("bytes_per_second", std::to_string(rate));
  EXPECT_NEAR(rate, 23040.0, 0.05 * 23040.0);
  (void)first;
  port.detach();
  device.detach();
  fs::remove_all(dir);
}

TEST(VirtualSerial, HangUpIsDetectedAndThePortReopensWhenTheDeviceReturns) {
  const auto dir = scratch_dir("hangup");
  EventLoop loop;
  VirtualSerialDevice device({.link_path = dir / "fc", .throttle = false});
  device.attach(loop, [](std::span<const std::uint8_t>) {});
  SerialPort port({.path = (dir / "fc").string(), .baud_rate = 230400, .reopen_interval = 20ms});
  port.open();
  std::vector<bool> states;
  std::string received;
  port.attach(
      loop, [&](std::span<const std::uint8_t> b) { received.append(b.begin(), b.end()); },
      [&](bool open) { states.push_back(open); });

  const std::string old_slave = device.slave_path();
  device.disconnect();
  run_until(
      loop, [&] { return !states.empty(); }, 2s);
  ASSERT_EQ(states, std::vector<bool>{false});
  EXPECT_FALSE(port.is_open());
  EXPECT_EQ(port.stats().hangups, 1u);

  // While the device is absent the port keeps trying without harm.
  run_until(
      loop, [] { return false; }, 100ms);
  device.reconnect();
  run_until(
      loop, [&] { return states.size() == 2; }, 2s);
  ASSERT_EQ(states, (std::vector<bool>{false, true}));
  EXPECT_TRUE(port.is_open());
  EXPECT_EQ(port.stats().reopens, 1u);

  const std::string hello = "after reconnect";
  device.send(std::span(reinterpret_cast<const std::uint8_t*>(hello.data()), hello.size()),
              ShaperClock::now());
  run_until(
      loop, [&] { return received.size() >= hello.size(); }, 2s);
  EXPECT_EQ(received, hello);
  port.detach();
  device.detach();
  fs::remove_all(dir);
}

TEST(VirtualSerial, ByteLossFaultIsVisibleOnTheWire) {
  const auto dir = scratch_dir("loss");
  EventLoop loop;
  VirtualSerialDevice device({.link_path = dir / "fc", .throttle = false, .seed = 11});
  device.attach(loop, [](std::span<const std::uint8_t>) {});
  device.set_faults(LinkDirection::to_driver, {.byte_loss_probability = 0.25});
  SerialPort port({.path = (dir / "fc").string(), .baud_rate = 230400});
  port.open();
  std::size_t received = 0;
  port.attach(loop, [&](std::span<const std::uint8_t> b) { received += b.size(); });
  const auto data = pattern(2000);
  for (int i = 0; i < 10; ++i) device.send(data, ShaperClock::now());
  const std::size_t expected = 20000 - device.shaper(LinkDirection::to_driver).stats().bytes_lost;
  run_until(
      loop, [&] { return received >= expected; }, 5s);
  EXPECT_EQ(received, expected);
  EXPECT_NEAR(static_cast<double>(received), 15000.0, 400.0);
  port.detach();
  device.detach();
  fs::remove_all(dir);
}

TEST(SerialPort, TalksToAPtyPairMadeBySocat) {
  // An independent pty pair (socat's), so SerialPort is not only tested against our own emulator.
  if (::system("command -v socat >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "socat is not installed (scripts/setup installs it)";
  const auto dir = scratch_dir("socat");
  const auto a = dir / "a";
  const auto b = dir / "b";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const std::string left = "pty,raw,echo=0,link=" + a.string();
    const std::string right = "pty,raw,echo=0,link=" + b.string();
    ::execlp("socat", "socat", left.c_str(), right.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  for (int i = 0; i < 200 && !(fs::exists(a) && fs::exists(b)); ++i)
    std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(fs::exists(a) && fs::exists(b)) << "socat did not create its ptys";

  EventLoop loop;
  SerialPort left({.path = a.string(), .baud_rate = 115200});
  SerialPort right({.path = b.string(), .baud_rate = 115200});
  left.open();
  right.open();
  std::vector<std::uint8_t> got;
  right.attach(loop, [&](std::span<const std::uint8_t> bytes) {
    got.insert(got.end(), bytes.begin(), bytes.end());
  });
  const auto data = pattern(1024);
  ASSERT_TRUE(left.write(data));
  run_until(
      loop, [&] { return got.size() >= data.size(); }, 5s);
  EXPECT_EQ(got, data);

  // socat exits when one side closes; our port on the other side sees a hang-up.
  bool hung_up = false;
  right.detach();
  left.attach(
      loop, [](std::span<const std::uint8_t>) {}, [&](bool open) { hung_up = !open; });
  right.close();
  ::kill(child, SIGTERM);
  run_until(
      loop, [&] { return hung_up; }, 3s);
  EXPECT_TRUE(hung_up);
  left.detach();
  ::waitpid(child, nullptr, 0);
  fs::remove_all(dir);
}

TEST(SerialPort, ClearErrors) {
  EXPECT_THROW(SerialPort({.path = "/dev/ttyS0", .baud_rate = 12345}), std::invalid_argument);
  SerialPort missing({.path = "/nonexistent/tty", .baud_rate = 230400});
  try {
    missing.open();
    FAIL() << "open of a missing device succeeded";
  } catch (const std::system_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent/tty"));
  }
  EXPECT_FALSE(missing.try_open());
}

}  // namespace
}  // namespace firmware_bridge::transport
