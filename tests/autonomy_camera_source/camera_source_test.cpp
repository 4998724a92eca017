// The autonomy's camera sources: URIs and their errors, a PNG recording made
// independently with OpenCV played back by file://, the recorder's own
// output, the rig's stream over a real Unix socket, and v4l2:// reporting an
// absent camera clearly.
#include "autonomy/camera_source/camera_source.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "firmware_bridge/camera/frame_server.hpp"

namespace autonomy::camera_source {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

fs::path scratch(const std::string& tag) {
  const fs::path p =
      fs::temp_directory_path() / ("hilrig-camsrc-" + std::to_string(::getpid()) + "-" + tag);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

std::string error_of(const std::string& uri) {
  try {
    open_camera_source(uri);
  } catch (const CameraSourceError& e) {
    return e.what();
  }
  return "";
}

TEST(CameraSourceUri, BadAddressesAreRejectedWithAClearMessage) {
  EXPECT_NE(error_of("/dev/video0").find("expected stream://"), std::string::npos);
  EXPECT_NE(error_of("rtsp://cam").find("unknown scheme 'rtsp'"), std::string::npos);
  EXPECT_NE(error_of("stream://udp:127.0.0.1:5000").find("expected stream://tcp"),
            std::string::npos);
  EXPECT_NE(error_of("stream://tcp:127.0.0.1:99999").find("stream://tcp:127.0.0.1:99999"),
            std::string::npos);
  EXPECT_NE(error_of("file://relative/path").find("absolute"), std::string::npos);
  EXPECT_NE(error_of("file:///nonexistent-hilrig-folder").find("is not a folder"),
            std::string::npos);
  EXPECT_NE(error_of("v4l2:///dev/video0?format=yuv").find("expected mono or rgb"),
            std::string::npos);
}

TEST(V4l2Source, AbsentDeviceIsReportedClearly) {
  const std::string message = error_of("v4l2:///dev/video-hilrig-absent");
  EXPECT_NE(message.find("/dev/video-hilrig-absent"), std::string::npos) << message;
  EXPECT_NE(message.find("absent"), std::string::npos) << message;
  const std::string by_index = error_of("v4l2://87");
  EXPECT_NE(by_index.find("/dev/video87"), std::string::npos) << by_index;
  // A character device that is no camera: OpenCV refuses it, and we say so.
  const std::string not_camera = error_of("v4l2:///dev/null");
  EXPECT_NE(not_camera.find("/dev/null"), std::string::npos) << not_camera;
}

TEST(FileSource, PlaysAnOpenCvRecordingAndSkipsBadEntries) {
  const fs::path dir = scratch("play");
  cv::Mat grey(12, 20, CV_8UC1);
  for (int v = 0; v < grey.rows; ++v) {
    for (int u = 0; u < grey.cols; ++u)
      grey.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(u * 10 + v);
  }
  cv::Mat colour(6, 4, CV_8UC3, cv::Scalar(255, 0, 0));  // pure blue in OpenCV's BGR
  ASSERT_TRUE(cv::imwrite((dir / "a.png").string(), grey));
  ASSERT_TRUE(cv::imwrite((dir / "b.png").string(), colour));
  {
    std::ofstream csv(dir / "frames.csv");
    csv << "sequence,timestamp_us,camera_id,exposure_us,file\n"
        << "5,1000000,0,4000,a.png\n"
        << "6,not-a-number,0,4000,a.png\n"   // malformed
        << "7,1050000,0,4000,missing.png\n"  // no such file
        << "9,1100000,2,3000,b.png\n";
  }
  auto source = open_camera_source("file://" + dir.string());
  CameraFrame f;
  ASSERT_TRUE(source->next(f, 0ms));
  EXPECT_EQ(f.sequence, 5u);
  EXPECT_EQ(f.timestamp_us, 1000000u);
  EXPECT_EQ(f.format, PixelFormat::mono8);
  ASSERT_EQ(f.width, 20);
  ASSERT_EQ(f.height, 12);
  EXPECT_EQ(f.data[static_cast<std::size_t>(3 * f.stride + 7)], 73);
  ASSERT_TRUE(source->next(f, 0ms));
  EXPECT_EQ(f.sequence, 9u);
  EXPECT_EQ(f.camera_id, 2u);
  EXPECT_EQ(f.format, PixelFormat::rgb8);
  EXPECT_EQ(f.data[0], 0);    // red
  EXPECT_EQ(f.data[2], 255);  // blue
  EXPECT_FALSE(source->next(f, 0ms)) << "end of the recording";
  EXPECT_EQ(source->stats().frames, 2u);
  EXPECT_EQ(source->stats().bad_input, 2u);
  EXPECT_EQ(source->stats().frames_missed, 3u);  // 6, 7, 8 never played
  fs::remove_all(dir);
}

TEST(FileSource, RecorderOutputPlaysBackIdentically) {
  const fs::path dir = scratch("record");
  std::vector<CameraFrame> frames;
  for (std::uint32_t s = 0; s < 3; ++s) {
    CameraFrame f;
    f.sequence = s;
    f.timestamp_us = 2000000 + 25000ULL * s;
    f.camera_id = 1;
    f.exposure_us = 5000;
    f.format = s == 1 ? PixelFormat::rgb8 : PixelFormat::mono8;
    f.width = 9;
    f.height = 5;
    f.stride = f.width * (s == 1 ? 3 : 1);
    f.data.resize(static_cast<std::size_t>(f.stride) * f.height);
    for (std::size_t i = 0; i < f.data.size(); ++i)
      f.data[i] = static_cast<std::uint8_t>(i * 13 + s);
    frames.push_back(f);
  }
  {
    FrameRecorder recorder(dir.string());
    for (const auto& f : frames) recorder.write(f);
  }
  auto source = open_camera_source("file://" + dir.string() + "?loop=1");
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& expected : frames) {
      CameraFrame f;
      ASSERT_TRUE(source->next(f, 0ms));
      EXPECT_EQ(f.sequence, expected.sequence);
      EXPECT_EQ(f.timestamp_us, expected.timestamp_us);
      EXPECT_EQ(f.format, expected.format);
      EXPECT_EQ(f.data, expected.data);
    }
  }
  fs::remove_all(dir);
}

TEST(StreamSource, ReceivesTheRigsFramesOverAUnixSocket) {
  const std::string path = "/tmp/hilrig-camsrc-" + std::to_string(::getpid()) + ".sock";
  firmware_bridge::camera::FrameServer server(
      firmware_bridge::transport::parse_device_uri("unix:" + path));
  auto source = open_camera_source("stream://unix:" + path);
  CameraFrame f;
  firmware_bridge::camera::FrameHeader h;
  h.camera_id = 2;
  h.pixel_format = PixelFormat::rgb8;
  h.width = 4;
  h.height = 2;
  h.stride = 12;
  h.timestamp_us = 777;
  std::vector<std::uint8_t> pixels(24);
  for (std::size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<std::uint8_t>(i);
  bool got = false;
  for (std::uint32_t s = 0; s < 50 && !got;
       ++s) {  // the first frames may go out before it connects
    h.sequence = s;
    server.publish(h, pixels);
    got = source->next(f, 20ms);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(f.camera_id, 2u);
  EXPECT_EQ(f.timestamp_us, 777u);
  EXPECT_EQ(f.format, PixelFormat::rgb8);
  EXPECT_EQ(f.data, pixels);
}

}  // namespace
}  // namespace autonomy::camera_source
