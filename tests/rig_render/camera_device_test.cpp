// The emulated camera end to end: render, sensor, faults, frame stream over a
// real Unix socket, decoded by the client the autonomy uses. The landing
// pattern's centre in the received (noisy) image must sit where OpenCV projects
// it; dropped frames show as sequence gaps, a frozen camera repeats its image,
// a disconnect is followed by a reconnect with the sequence restarting.
#include "rig/render/camera_device.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>

#include "firmware_bridge/camera/frame_client.hpp"
#include "test_support.hpp"

namespace rig::render {
namespace {

using namespace std::chrono_literals;
namespace fbc = firmware_bridge::camera;

class CameraDeviceTest : public ::testing::Test {
 protected:
  CameraDeviceTest()
      : camera_(load_camera_config(test::camera_file("landing_bottom"), 0.25)),
        ground_(load_ground_appearance(test::models_dir() / "render" / "arena_appearance.yaml")),
        pattern_(load_landing_pattern(test::models_dir() / "arenas" / "landing_pattern.yaml")),
        address_(firmware_bridge::transport::parse_device_uri(
            "unix:/tmp/hilrig-camdev-" + std::to_string(::getpid()) + ".sock")),
        device_(camera_, ground_, address_, {}, 7) {
    add_landing_vehicle(scene_, pattern_, {10.0, 5.0}, 0.3);
    mav_.p_world_m = {10.6, 4.7, 7.0};
    mav_.q_world_body = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY());
  }

  // Captures until the client has a frame (it connects during the first captures).
  bool capture_and_receive(fbc::FrameClient& client, fbc::Frame& out,
                           const CameraDeviceFaults& faults = {}) {
    for (int i = 0; i < 40; ++i) {
      device_.capture(scene_, mav_, time_us_ += 25000, faults);
      if (client.next(out, 20ms)) return true;
    }
    return false;
  }

  CameraConfig camera_;
  GroundAppearance ground_;
  LandingPattern pattern_;
  firmware_bridge::transport::DeviceUri address_;
  CameraDevice device_;
  Scene scene_;
  Pose mav_;
  std::uint64_t time_us_ = 1'000'000;
};

TEST_F(CameraDeviceTest, PatternCentreInTheReceivedImageIsWhereOpenCvProjectsIt) {
  fbc::FrameClient client(address_);
  fbc::Frame frame;
  ASSERT_TRUE(capture_and_receive(client, frame));
  EXPECT_EQ(frame.header.camera_id, camera_.camera_id);
  EXPECT_EQ(frame.header.width, static_cast<std::uint32_t>(camera_.lens.width_px));
  EXPECT_GT(frame.header.exposure_us, 0u);

  const Pose cam = device_.renderer().camera_pose(mav_);
  auto project = [&](const Eigen::Vector3d& p_world) {
    const Eigen::Vector3d p = cam.q_world_body.conjugate() * (p_world - cam.p_world_m);
    const auto& l = camera_.lens;
    const cv::Mat K = (cv::Mat_<double>(3, 3) << l.fx_px, 0, l.cx_px, 0, l.fy_px, l.cy_px, 0, 0, 1);
    const cv::Mat d = (cv::Mat_<double>(4, 1) << l.distortion[0], l.distortion[1], l.distortion[2],
                       l.distortion[3]);
    std::vector<cv::Point2d> px;
    cv::fisheye::projectPoints(std::vector<cv::Point3d>{{p.x(), p.y(), p.z()}}, px, cv::Vec3d(),
                               cv::Vec3d(), K, d);
    return Eigen::Vector2d(px[0].x, px[0].y);
  };
  const double h = pattern_.platform_height_m;
  const Eigen::Vector2d centre = project({10.0, 5.0, h});
  const double radius_px =
      (project({10.0 + pattern_.outer_diameter_m / 2, 5.0, h}) - centre).norm();
  ASSERT_GT(radius_px, 8.0) << "pattern too small in the test's view";
  // Dark pixels inside the circle's image: the ring and the cross, symmetric about the centre.
  double su = 0, sv = 0;
  int n = 0;
  const int w = static_cast<int>(frame.header.width), hgt = static_cast<int>(frame.header.height);
  for (int v = 0; v < hgt; ++v) {
    for (int u = 0; u < w; ++u) {
      if ((Eigen::Vector2d(u, v) - centre).norm() > radius_px + 1.5) continue;
      if (frame.payload[static_cast<std::size_t>(v) * frame.header.stride + u] > 50) continue;
      su += u;
      sv += v;
      ++n;
    }
  }
  ASSERT_GT(n, 30);
  EXPECT_LT((Eigen::Vector2d(su / n, sv / n) - centre).norm(), 1.0) << "dark pixels " << n;
}

TEST_F(CameraDeviceTest, DroppedFrozenAndDisconnectedFaultsReachTheReader) {
  fbc::FrameClientOptions options;
  options.reconnect_interval = 10ms;
  fbc::FrameClient client(address_, options);
  fbc::Frame first, f;
  ASSERT_TRUE(capture_and_receive(client, first));

  CameraDeviceFaults drop;
  drop.drop = true;
  const auto missed_before = client.decoder_stats().frames_missed;
  device_.capture(scene_, mav_, time_us_ += 25000, drop);
  device_.capture(scene_, mav_, time_us_ += 25000, drop);
  ASSERT_TRUE(capture_and_receive(client, f));
  EXPECT_EQ(client.decoder_stats().frames_missed - missed_before, 2u);

  CameraDeviceFaults freeze;
  freeze.freeze = true;
  const fbc::Frame before = f;
  ASSERT_TRUE(capture_and_receive(client, f, freeze));
  EXPECT_EQ(f.payload, before.payload) << "a frozen camera repeats its image";
  EXPECT_GT(f.header.sequence, before.header.sequence) << "with fresh headers";

  CameraDeviceFaults off;
  off.disconnected = true;
  device_.capture(scene_, mav_, time_us_ += 25000, off);
  EXPECT_FALSE(client.next(f, 50ms));
  EXPECT_FALSE(client.connected());
  ASSERT_TRUE(capture_and_receive(client, f));  // back on the bus
  EXPECT_EQ(client.stats().disconnects, 1u);
  EXPECT_EQ(client.decoder_stats().sequence_restarts, 1u);
  EXPECT_LT(f.header.sequence, 40u);
}

}  // namespace
}  // namespace rig::render
