// The threaded parts driven concurrently over real sockets, for ThreadSanitizer
// (scripts/build --tsan, scripts/test --tsan; .ci/run) and as behaviour tests
// in every other build:
//   - the target tracker's detector threads (one PerceptionRunner worker per
//     camera) fed by two camera streams that a rig thread publishes on real
//     Unix sockets, while the control loop reads, steps and logs;
//   - the radio relay: several nodes sending on their own threads through
//     real UDP ports, receivers on their own threads, two relays at once;
//   - camera servers, each on its own thread, with frame clients on theirs.
// The relay and the camera servers are single-threaded by design (one owner
// thread, non-blocking sockets); what TSan checks there is that instances on
// different threads share no hidden state and that their peers' threads only
// meet them through the kernel.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <numbers>
#include <set>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "autonomy/app/target_tracker.hpp"
#include "autonomy/estimation/estimation_params.hpp"
#include "firmware_bridge/camera/frame_client.hpp"
#include "firmware_bridge/camera/frame_server.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"
#include "rig/devices/radio_relay.hpp"
#include "synthetic_scene.hpp"

namespace {

namespace fs = std::filesystem;
namespace camera = firmware_bridge::camera;
namespace transport = firmware_bridge::transport;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

const fs::path kModels = fs::path(HILRIG_TEST_SOURCE_DIR) / "models";

fs::path socket_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig-threads-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// ---- the tracker's detector threads -------------------------------------------------

// A MAV hovering 7 m above the ground, the pattern 5 m ahead: in both cameras
// (the geometry of tests/autonomy_perception/perception_runner_test.cpp).
struct HoverScene {
  autonomy::perception::PerceptionConfig config = perception_test::repository_config();
  autonomy::app::TargetTrackerParams params =
      autonomy::app::TargetTrackerParams::load(kModels / "autonomy/onboard.yaml");
  Eigen::Vector3d mav_ned_m{0.0, 0.0, -7.0};
  Eigen::Vector2d pattern_ned_m{5.0, 0.5};
  // The field frame has x east, y north.
  Eigen::Vector2d pattern_field_m() const { return {pattern_ned_m.y(), pattern_ned_m.x()}; }
  autonomy::app::NavigationSample navigation_at(double t_s) const {
    return {t_s, Eigen::Quaterniond::Identity(),
            Eigen::Vector3d(mav_ned_m.y(), mav_ned_m.x(),
                            -mav_ned_m.z() - params.body_origin_above_ground_on_feet_m)};
  }
};

// Half-resolution images of one camera, a few noise seeds.
std::vector<cv::Mat> render_camera(const HoverScene& scene, int camera_index) {
  const auto model = scene.config.cameras[camera_index].scaled(0.5);
  perception_test::BodyPose pose;
  pose.p_ground_body_m = scene.mav_ned_m;
  const std::vector<perception_test::PlanarObject> objects{
      perception_test::landing_pattern(scene.config.pattern, scene.pattern_ned_m, 0.4)};
  std::vector<cv::Mat> images;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    perception_test::RenderOptions options;
    options.seed = seed;
    images.push_back(perception_test::render(model, pose, scene.config.pattern, objects, options));
  }
  return images;
}

// The rig's side: both cameras at 40 Hz each, stamped on the shared clock, for `duration`.
void publish_cameras(std::vector<camera::FrameServer*> servers,
                     const std::vector<std::vector<cv::Mat>>& images, const std::vector<int>& ids,
                     Clock::time_point t0, std::chrono::milliseconds duration,
                     std::atomic<int>& published) {
  std::uint32_t sequence = 0;
  auto next = Clock::now();
  while (Clock::now() - t0 < duration) {
    for (auto* s : servers) s->poll(1ms);
    if (Clock::now() < next) continue;
    next += 25ms;
    for (std::size_t c = 0; c < servers.size(); ++c) {
      const cv::Mat& image = images[c][sequence % images[c].size()];
      camera::FrameHeader h;
      h.camera_id = static_cast<std::uint16_t>(ids[c]);
      h.sequence = sequence;
      h.width = static_cast<std::uint32_t>(image.cols);
      h.height = static_cast<std::uint32_t>(image.rows);
      h.stride = h.width;
      h.timestamp_us = static_cast<std::uint64_t>(
          std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t0).count());
      servers[c]->publish(h, std::span<const std::uint8_t>(image.data, image.total()));
      ++published;
    }
    ++sequence;
  }
}

TEST(ThreadedParts, TheTrackersDetectorThreadsOnTwoLiveCameraStreams) {
  const HoverScene scene;
  const fs::path dir = socket_dir("tracker");
  const std::vector<std::vector<cv::Mat>> images{render_camera(scene, 0), render_camera(scene, 1)};
  camera::FrameServer bottom(transport::parse_device_uri("unix:" + (dir / "bottom.sock").string()));
  camera::FrameServer front(transport::parse_device_uri("unix:" + (dir / "front.sock").string()));
  autonomy::app::TargetTracker tracker(
      scene.config,
      autonomy::estimation::load_estimation_params(kModels / "autonomy/estimation.yaml"),
      scene.params,
      {{"bottom", "stream://unix:" + (dir / "bottom.sock").string()},
       {"front", "stream://unix:" + (dir / "front.sock").string()}},
      firmware_bridge::field_frame::FieldFrame({24.4539, 54.3773, 5.0}, std::numbers::pi / 2),
      /*synchronous=*/false);  // the aircraft's way: frames to the detectors as they arrive

  const auto t0 = Clock::now();
  std::atomic<int> published{0};
  std::thread rig(publish_cameras, std::vector<camera::FrameServer*>{&bottom, &front},
                  std::cref(images),
                  std::vector<int>{scene.config.cameras[0].id, scene.config.cameras[1].id}, t0,
                  2500ms, std::ref(published));
  // The control loop at 50 Hz: navigation at 100 Hz up to now, frames, a step.
  std::optional<autonomy::missions::TargetEstimate> last;
  std::set<int> cameras_fused;
  double nav_t_s = 0;
  std::string summary;
  while (Clock::now() - t0 < 2800ms) {
    const double now_s = std::chrono::duration<double>(Clock::now() - t0).count();
    for (; nav_t_s <= now_s + 0.01; nav_t_s += 0.01)
      tracker.add_navigation(scene.navigation_at(nav_t_s));
    tracker.read_cameras();
    if (const auto estimate = tracker.step(now_s)) last = estimate;
    for (const auto& d : tracker.last_detections()) cameras_fused.insert(d.camera_id);
    summary = tracker.summary();  // reads the workers' counters while they run
    std::this_thread::sleep_for(20ms);
  }
  rig.join();

  // How many frames 2.5 s of wall time publishes depends on the machine's load and
  // the sanitizer (about 200 idle, 108 seen under TSan beside a full-resolution run):
  // enough for the detectors to run concurrently is what matters.
  EXPECT_GE(published.load(), 40);
  const auto& stats = tracker.stats();
  // A realtime camera drops frames for a slow reader (queue of 2): a loaded machine or
  // a sanitizer build reads fewer than were published, but never few.
  EXPECT_GE(stats.frames, published.load() / 4) << summary;
  EXPECT_LE(stats.frames, published.load()) << summary;
  EXPECT_EQ(stats.frames_bad, 0) << summary;
  EXPECT_GT(stats.accepted, 20) << summary;
  EXPECT_EQ(cameras_fused.size(), 2u) << "both detector threads delivered; " << summary;
  ASSERT_TRUE(last) << summary;
  EXPECT_NEAR(last->p_world_m[0], scene.pattern_field_m().x(), 0.15) << summary;
  EXPECT_NEAR(last->p_world_m[1], scene.pattern_field_m().y(), 0.15) << summary;
  fs::remove_all(dir);
}

// ---- the radio relay --------------------------------------------------------------

constexpr int kMavs = 3;
constexpr int kPerMav = 150;
constexpr int kCorrections = 100;

std::vector<std::uint8_t> datagram(int node, int k) {
  const std::string text = std::to_string(node) + ":" + std::to_string(k);
  return {text.begin(), text.end()};
}

struct RelayExchange {
  std::vector<std::vector<int>> ground_heard{kMavs};  // per MAV, the k of each datagram in order
  std::vector<std::vector<int>> mav_heard{kMavs};     // the base station's, at each MAV
  std::vector<rig::devices::RadioLinkCounters> links;
};

// Node threads send through real UDP ports, receiver threads listen, and this
// thread runs the relay on a period grid until everything is delivered.
RelayExchange run_relay_exchange(std::uint64_t seed) {
  rig::devices::RadioRelay relay({.latency_s = 0.02, .loss_probability = 0.0, .queue_limit = 4096},
                                 seed, 20'000'000);
  RelayExchange out;
  relay.add_local_endpoint(
      "ground", [&](std::int64_t, const std::string& from, std::span<const std::uint8_t> d) {
        const std::string text(d.begin(), d.end());
        const int node = std::stoi(text.substr(0, text.find(':')));
        EXPECT_EQ(from, "mav" + std::to_string(node));
        out.ground_heard[node].push_back(std::stoi(text.substr(text.find(':') + 1)));
      });
  std::vector<std::unique_ptr<transport::UdpEndpoint>> listeners;
  relay.add_endpoint("basestation", std::nullopt);
  for (int i = 0; i < kMavs; ++i) {
    listeners.push_back(std::make_unique<transport::UdpEndpoint>());
    relay.add_endpoint("mav" + std::to_string(i), listeners.back()->local_address());
    relay.add_route("mav" + std::to_string(i), "ground");
    relay.add_route("basestation", "mav" + std::to_string(i));
  }
  std::atomic<int> senders_left{kMavs + 1};
  std::atomic<bool> done{false};
  std::vector<std::thread> threads;
  std::vector<transport::UdpAddress> ports;
  for (int i = 0; i < kMavs; ++i) ports.push_back(relay.port_of("mav" + std::to_string(i)));
  const auto base_port = relay.port_of("basestation");
  for (int i = 0; i < kMavs; ++i) {
    threads.emplace_back([&, i] {
      transport::UdpEndpoint socket;
      for (int k = 0; k < kPerMav; ++k) {
        socket.send_to(ports[i], datagram(i, k));
        std::this_thread::sleep_for(1ms);
      }
      --senders_left;
    });
    threads.emplace_back([&, i] {  // the MAV's corrections receiver
      std::uint8_t buffer[64];
      while (!done) {
        while (const auto n = listeners[i]->receive(buffer)) {
          const std::string text(buffer, buffer + *n);
          out.mav_heard[i].push_back(std::stoi(text.substr(text.find(':') + 1)));
        }
        std::this_thread::sleep_for(1ms);
      }
    });
  }
  threads.emplace_back([&] {
    transport::UdpEndpoint socket;
    for (int k = 0; k < kCorrections; ++k) {
      socket.send_to(base_port, datagram(kMavs, k));
      std::this_thread::sleep_for(2ms);
    }
    --senders_left;
  });
  std::int64_t t_ns = 0;
  int quiet_periods = 0;
  while (quiet_periods < 10) {  // 10 periods after the last sender, for the latency
    t_ns += 20'000'000;
    relay.receive(t_ns);
    relay.deliver(t_ns);
    quiet_periods = senders_left == 0 && relay.in_flight() == 0 ? quiet_periods + 1 : 0;
    std::this_thread::sleep_for(3ms);
  }
  std::this_thread::sleep_for(50ms);  // the receivers take what the kernel holds
  done = true;
  for (auto& t : threads) t.join();
  out.links = relay.link_counters();
  return out;
}

void expect_in_order(const std::vector<int>& heard, int count, const std::string& what) {
  ASSERT_EQ(heard.size(), static_cast<std::size_t>(count)) << what;
  for (int k = 0; k < count; ++k) ASSERT_EQ(heard[k], k) << what << " datagram " << k;
}

TEST(ThreadedParts, TwoRadioRelaysWithSendersAndReceiversOnTheirOwnThreads) {
  RelayExchange a, b;
  std::thread other([&] { b = run_relay_exchange(2); });
  a = run_relay_exchange(1);
  other.join();
  for (const RelayExchange* x : {&a, &b}) {
    for (int i = 0; i < kMavs; ++i) {
      expect_in_order(x->ground_heard[i], kPerMav, "mav" + std::to_string(i) + " > ground");
      expect_in_order(x->mav_heard[i], kCorrections, "basestation > mav" + std::to_string(i));
    }
    for (const auto& l : x->links) {
      EXPECT_EQ(l.sent, l.delivered) << l.from << ">" << l.to;
      EXPECT_EQ(l.send_failures, 0u) << l.from << ">" << l.to;
    }
  }
}

// ---- camera servers -----------------------------------------------------------------

constexpr int kFrames = 60;
constexpr std::uint32_t kWidth = 64, kHeight = 48;

std::uint8_t pixel(std::uint32_t sequence, std::size_t i) {
  return static_cast<std::uint8_t>((sequence * 31 + i * 7) & 0xFF);
}

// One camera: waits for its readers, then publishes every frame in lockstep.
void serve_frames(camera::FrameServer& server, std::size_t readers) {
  const auto deadline = Clock::now() + 5s;
  while (server.reader_count() < readers && Clock::now() < deadline) server.poll(5ms);
  std::vector<std::uint8_t> payload(kWidth * kHeight);
  for (std::uint32_t s = 0; s < kFrames; ++s) {
    for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = pixel(s, i);
    camera::FrameHeader h;
    h.sequence = s;
    h.width = kWidth;
    h.height = kHeight;
    h.stride = kWidth;
    h.timestamp_us = 1000u * s;
    EXPECT_TRUE(server.publish(h, payload)) << "frame " << s;
  }
}

// One reader: every frame, in order, with the pixels sent.
void read_frames(const transport::DeviceUri& address, int& good) {
  camera::FrameClient client(address);
  camera::Frame f;
  for (std::uint32_t s = 0; s < kFrames; ++s) {
    if (!client.next(f, 5s)) return;
    bool same = f.header.sequence == s && f.payload.size() == kWidth * kHeight;
    for (std::size_t i = 0; same && i < f.payload.size(); ++i) same = f.payload[i] == pixel(s, i);
    good += same ? 1 : 0;
  }
}

TEST(ThreadedParts, CameraServersAndTheirClientsEachOnTheirOwnThread) {
  const fs::path dir = socket_dir("cameras");
  constexpr int kServers = 3, kReaders = 2;
  std::vector<std::unique_ptr<camera::FrameServer>> servers;
  for (int s = 0; s < kServers; ++s) {
    servers.push_back(std::make_unique<camera::FrameServer>(
        transport::parse_device_uri("unix:" +
                                    (dir / ("cam" + std::to_string(s) + ".sock")).string()),
        camera::FrameServerOptions{.mode = camera::DeliveryMode::lockstep}));
  }
  std::vector<std::thread> threads;
  std::vector<int> good(kServers * kReaders, 0);
  for (int s = 0; s < kServers; ++s) {
    threads.emplace_back(serve_frames, std::ref(*servers[s]), kReaders);
    for (int r = 0; r < kReaders; ++r)
      threads.emplace_back(read_frames, servers[s]->address(), std::ref(good[s * kReaders + r]));
  }
  for (auto& t : threads) t.join();
  for (int i = 0; i < kServers * kReaders; ++i)
    EXPECT_EQ(good[i], kFrames) << "camera " << i / kReaders << " reader " << i % kReaders;
  for (const auto& s : servers) {
    EXPECT_EQ(s->stats().frames_sent, std::uint64_t{kFrames * kReaders});
    EXPECT_EQ(s->stats().lockstep_timeouts, 0u);
  }
  fs::remove_all(dir);
}

}  // namespace
