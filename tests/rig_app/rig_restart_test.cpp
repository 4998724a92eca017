// Crash and restart, with real processes: a run folder that holds a run is
// refused by `rig run` unless --force; a `rig serve` killed with SIGKILL hangs up
// every program attached to it (the pty reader sees a hang-up, the camera
// stream client end of file) and its devices are gone; `rig serve` restarted on
// the same --out makes the same device paths and ports, and a bench driver
// that kept its configuration (and even its open bus socket) works again.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "firmware_bridge/camera/frame_client.hpp"
#include "firmware_bridge/payload/can_conversion.hpp"
#include "firmware_bridge/payload/payload_codec.hpp"
#include "firmware_bridge/transport/can_bus.hpp"
#include "firmware_bridge/transport/uri.hpp"
#include "rig/supervisor/child_process.hpp"

namespace {

namespace fs = std::filesystem;
namespace camera = firmware_bridge::camera;
namespace pl = firmware_bridge::payload;
namespace transport = firmware_bridge::transport;
using namespace std::chrono_literals;
using rig::supervisor::ChildProcess;
using rig::supervisor::ChildSpec;
using ::testing::HasSubstr;
using Clock = std::chrono::steady_clock;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
const fs::path kBinary = HILRIG_TEST_BINARY_DIR;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig-restart-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::vector<std::string> rig_run(const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv = {(kBinary / "bin/rig").string(),
                                   "run",
                                   (kSource / "tests/rig_app/data/c1_landing_short.yaml").string(),
                                   "--out",
                                   out.string(),
                                   "--plot-script",
                                   "",
                                   "--camera-scale",
                                   "0.25"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

TEST(RigRunFolder, AFolderThatHoldsARunIsRefusedUnlessForced) {
  const fs::path dir = fresh_dir("refuse");
  const fs::path out = dir / "run";
  {
    ChildProcess first({.name = "rig", .argv = rig_run(out), .log_path = dir / "first.log"});
    const auto status = first.wait_for(120s);
    ASSERT_TRUE(status) << read_text(dir / "first.log");
    ASSERT_TRUE(fs::exists(out / "result.json")) << read_text(dir / "first.log");
  }
  const std::string recording = read_text(out / "run.mcap");
  const std::string result = read_text(out / "result.json");
  std::ofstream(out / "notes.txt") << "the user's own file\n";

  ChildProcess second({.name = "rig", .argv = rig_run(out), .log_path = dir / "second.log"});
  const auto refused = second.wait_for(20s);
  ASSERT_TRUE(refused) << "a refused run must end at once";
  EXPECT_TRUE(refused->exited && refused->code == 2) << refused->describe();
  const std::string message = read_text(dir / "second.log");
  EXPECT_THAT(message, HasSubstr("rig: run folder '" + out.string() + "' already holds a run"));
  EXPECT_THAT(message, HasSubstr("--force"));
  EXPECT_EQ(read_text(out / "run.mcap"), recording) << "a refused run touched the recording";
  EXPECT_EQ(read_text(out / "result.json"), result);

  // --force replaces the run: stopped early, its result is the new one (seed 7) and
  // nothing of the first is left but the user's file.
  ChildProcess forced({.name = "rig",
                       .argv = rig_run(out, {"--force", "--seed", "7"}),
                       .log_path = dir / "forced.log"});
  for (int i = 0; i < 400 && fs::exists(out / "result.json"); ++i)
    std::this_thread::sleep_for(25ms);
  EXPECT_FALSE(fs::exists(out / "result.json")) << "the first run's result is still there";
  std::this_thread::sleep_for(2s);
  forced.request_stop();
  const auto stopped = forced.wait_for(30s);
  ASSERT_TRUE(stopped) << read_text(dir / "forced.log");
  const auto replaced = read_json(out / "result.json");
  EXPECT_EQ(replaced["seed"], 7) << replaced.dump(2);
  EXPECT_EQ(replaced["outcome"], "aborted");
  EXPECT_NE(read_text(out / "run.mcap"), recording);
  EXPECT_EQ(read_text(out / "notes.txt"), "the user's own file\n");
  fs::remove_all(dir);
}

// A bench PC's view of one serve session's devices.
struct BenchView {
  std::string fc, feet, camera_socket, payload_bus, downlink;
};

BenchView bench_view(const nlohmann::json& map) {
  const auto& v = map.at("vehicles").at(0);
  const std::string down = v.at("cameras").at("down");
  const std::string unix_prefix = "stream://unix:";
  EXPECT_EQ(down.rfind(unix_prefix, 0), 0u) << down;
  return {v.at("flight_controller"), v.at("foot_switches"), down.substr(unix_prefix.size()),
          v.at("payload_bus"), map.at("downlink")};
}

std::vector<std::string> rig_serve(const fs::path& out) {
  // The picking bench has every kind of device: ptys, a camera stream, the payload bus.
  return {(kBinary / "bin/rig").string(),
          "serve",
          (kSource / "models/scenarios/c3_picking_bench.yaml").string(),
          "--out",
          out.string(),
          "--camera-scale",
          "0.25"};
}

// The session's device map, once it has printed it (its line on stdout follows the file).
nlohmann::json wait_for_device_map(const fs::path& out, const fs::path& log) {
  for (int i = 0; i < 400 && read_text(log).find(R"("scenario":)") == std::string::npos; ++i)
    std::this_thread::sleep_for(25ms);
  EXPECT_TRUE(fs::exists(out / "devices.json")) << read_text(log);
  return fs::exists(out / "devices.json") ? read_json(out / "devices.json") : nlohmann::json{};
}

// Bytes read from a non-blocking descriptor within `timeout` (stops at EOF or an error).
std::size_t bytes_within(int fd, std::chrono::milliseconds timeout) {
  std::size_t total = 0;
  const auto end = Clock::now() + timeout;
  char buffer[4096];
  while (Clock::now() < end) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) total += static_cast<std::size_t>(n);
    if (n == 0 || (n < 0 && errno != EAGAIN)) break;
    if (n < 0) std::this_thread::sleep_for(10ms);
  }
  return total;
}

int connect_unix(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) < 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Payload status frames the bench driver's bus receives within `timeout`; it sends
// a magnet command (off) every 100 ms as a driver does, which also announces it to the hub.
int payload_status_within(transport::CanBus& bus, std::chrono::milliseconds timeout) {
  const auto ids = pl::PayloadIds{};
  int status = 0;
  std::uint8_t seq = 0;
  const auto end = Clock::now() + timeout;
  auto next_command = Clock::now();
  while (Clock::now() < end) {
    if (Clock::now() >= next_command) {
      bus.send(pl::to_can_frame(pl::encode_magnet_command(ids, {seq++, false})));
      next_command += 100ms;
    }
    while (const auto frame = bus.receive()) status += frame->id == ids.status() ? 1 : 0;
    std::this_thread::sleep_for(5ms);
  }
  return status;
}

TEST(RigServeRestart, AKilledServeHangsUpAndARestartMakesTheSameDevices) {
  const fs::path dir = fresh_dir("serve");
  const fs::path out = dir / "run";
  auto serve = std::make_unique<ChildProcess>(
      ChildSpec{.name = "rig serve", .argv = rig_serve(out), .log_path = dir / "serve1.log"});
  const auto first_map = wait_for_device_map(out, dir / "serve1.log");
  ASSERT_FALSE(first_map.empty());
  const BenchView first = bench_view(first_map);

  const int fc = ::open(first.fc.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(fc, 0) << first.fc << ": " << std::strerror(errno);
  EXPECT_GT(bytes_within(fc, 500ms), 0u) << "the emulated N1 sends nothing";
  const int stream = connect_unix(first.camera_socket);
  ASSERT_GE(stream, 0) << first.camera_socket << ": " << std::strerror(errno);
  ASSERT_EQ(::fcntl(stream, F_SETFL, O_NONBLOCK), 0);
  EXPECT_GT(bytes_within(stream, 500ms), 0u) << "the camera streams nothing";
  camera::FrameClient client(transport::parse_device_uri("unix:" + first.camera_socket));
  camera::Frame frame;
  EXPECT_TRUE(client.next(frame, 2s));
  auto bus = transport::open_can_bus(first.payload_bus);
  EXPECT_GT(payload_status_within(*bus, 500ms), 10);

  const std::string target = fs::read_symlink(first.fc).string();
  ASSERT_EQ(::kill(serve->pid(), SIGKILL), 0);
  const auto killed = serve->wait_for(5s);
  ASSERT_TRUE(killed);
  EXPECT_EQ(killed->signal, SIGKILL);

  // The hang-up, as each attached program sees it.
  pollfd p{.fd = fc, .events = POLLIN, .revents = 0};
  ASSERT_EQ(::poll(&p, 1, 1000), 1);
  EXPECT_TRUE(p.revents & POLLHUP) << "revents " << p.revents;
  EXPECT_LT(::write(fc, "x", 1), 0);
  EXPECT_EQ(errno, EIO);
  std::size_t tail = 0;
  char buffer[65536];
  ssize_t n = 0;
  ::fcntl(stream, F_SETFL, 0);
  while ((n = ::read(stream, buffer, sizeof buffer)) > 0) tail += static_cast<std::size_t>(n);
  EXPECT_EQ(n, 0) << "the camera stream ended with an error, not end of file";
  ::close(stream);
  int buffered = 0;  // frames that arrived before the hang-up are still delivered
  while (client.next(frame, 300ms) && buffered < 100) ++buffered;
  EXPECT_FALSE(client.connected());
  EXPECT_EQ(client.stats().disconnects, 1u);
  // The devices are gone: the pty the link pointed to no longer exists, the socket
  // has no listener.
  EXPECT_FALSE(fs::exists(target)) << target;
  EXPECT_FALSE(fs::exists(first.fc)) << "the link still resolves";
  EXPECT_EQ(connect_unix(first.camera_socket), -1);
  EXPECT_EQ(errno, ECONNREFUSED);

  serve = std::make_unique<ChildProcess>(
      ChildSpec{.name = "rig serve", .argv = rig_serve(out), .log_path = dir / "serve2.log"});
  const auto second_map = wait_for_device_map(out, dir / "serve2.log");
  ASSERT_FALSE(second_map.empty());
  EXPECT_EQ(second_map, first_map) << "the restart changed the device map";
  EXPECT_TRUE(fs::exists(out / "previous/run.mcap")) << "the killed session's recording is lost";
  EXPECT_EQ(read_json(out / "previous/devices.json"), first_map);

  // The bench PC, configured as before, works again: the same link path opens the
  // new pty, the same client object reconnects, the same bus socket hears the node.
  const int fc2 = ::open(first.fc.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  ASSERT_GE(fc2, 0) << first.fc << ": " << std::strerror(errno);
  EXPECT_GT(bytes_within(fc2, 500ms), 0u);
  EXPECT_TRUE(client.next(frame, 3s)) << "the camera client did not reconnect";
  EXPECT_EQ(client.stats().connects, 2u);
  EXPECT_GT(payload_status_within(*bus, 1s), 10);
  ::close(fc2);
  ::close(fc);
  serve->request_stop();
  const auto stopped = serve->wait_for(5s);
  ASSERT_TRUE(stopped);
  EXPECT_EQ(stopped->code, 0) << stopped->describe();
  fs::remove_all(dir);
}

}  // namespace
