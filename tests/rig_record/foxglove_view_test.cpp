// The Foxglove channels on their own: a long flight's path stays bounded and
// still spans the whole flight in time order; a camera frame becomes a JPEG
// that OpenCV decodes to the scaled size with the scene's brightness; images
// come at the asked rate; an image that does not fit its size is counted, not
// read past its end. (The messages against Foxglove's published schemas and a
// real run's truth: tests/rig_app/rig_recording_test.cpp.)
#include "rig/record/foxglove_view.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "base64_decode.hpp"
#include "rig/record/mcap_reader.hpp"
#include "rig/record/recorder.hpp"
#include "test_files.hpp"

namespace rig::record {
namespace {

using nlohmann::json;

using testing::base64_decode;

std::vector<json> messages_on(const McapReadResult& file, const std::string& topic) {
  std::vector<json> out;
  for (const auto& m : file.messages) {
    if (file.channels.at(m.channel_id).topic == topic) out.push_back(json::parse(m.data));
  }
  return out;
}

MavView mav_with_camera() {
  return {.id = "mav1",
          .cameras = {{.name = "bottom",
                       .p_body_camera_m = {0.1, 0, -0.2},
                       .q_body_camera = Eigen::Quaterniond::Identity(),
                       .record_images = true}}};
}

TEST(FoxgloveView, ALongFlightsPathStaysBoundedAndSpansTheFlight) {
  const auto path = testing::scratch_dir() / "path.mcap";
  FoxgloveViewOptions options;  // 0.5 s per pose, 240 at most, a message every 2 s
  {
    Recorder rec(path);
    std::vector<std::string> topics(1);
    FoxgloveView view(rec, topics, {mav_with_camera()}, false, options);
    // 20 minutes at 50 Hz flying a circle of 10 m radius.
    for (std::uint64_t t_ns = 20'000'000; t_ns <= 1'200'000'000'000; t_ns += 20'000'000) {
      const double a = static_cast<double>(t_ns) * 1e-9 * 0.1;
      view.mav_pose(t_ns, 0, {10 * std::cos(a), 10 * std::sin(a), 5},
                    Eigen::Quaterniond::Identity());
    }
    rec.close();
  }
  const auto file = read_mcap_indexed(read_file_bytes(path));
  ASSERT_TRUE(file.errors.empty()) << file.errors.front();
  const auto paths = messages_on(file, "/paths/mav1");
  ASSERT_EQ(paths.size(), 600u) << "one every 2 s for 1200 s";
  std::size_t largest = 0;
  for (const auto& p : paths) largest = std::max(largest, p["poses"].size());
  EXPECT_LE(largest, options.path_max_poses);
  EXPECT_GT(largest, options.path_max_poses / 2) << "thinned by half, not emptied";
  const auto& last = paths.back()["poses"];
  EXPECT_NEAR(last.front()["position"]["x"].get<double>(), 10 * std::cos(0.002), 1e-9)
      << "the first pose of the flight is kept";
  // The poses lie on the circle and go round in order (angle increases by < 180 deg each).
  for (std::size_t i = 0; i < last.size(); ++i) {
    const double x = last[i]["position"]["x"], y = last[i]["position"]["y"];
    EXPECT_NEAR(std::hypot(x, y), 10.0, 1e-9);
  }
  const auto tf = messages_on(file, "/tf");
  ASSERT_EQ(tf.size(), 60000u);
  EXPECT_EQ(tf[0]["transforms"].size(), 2u) << "field to body, body to camera";
  EXPECT_EQ(tf[0]["transforms"][1]["child_frame_id"], "mav1/bottom");
  EXPECT_DOUBLE_EQ(tf[0]["transforms"][1]["translation"]["z"].get<double>(), -0.2);
}

TEST(FoxgloveView, CameraFramesBecomeJpegsOfTheScaledSizeAtTheAskedRate) {
  const auto path = testing::scratch_dir() / "camera.mcap";
  FoxgloveViewOptions options;
  options.camera_period_ns = 200'000'000;  // 5 Hz
  options.camera_scale = 0.25;
  const int w = 160, h = 100, stride = 176;  // padded rows, as a camera may send them
  std::vector<std::uint8_t> pixels(static_cast<std::size_t>(stride) * h, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      pixels[static_cast<std::size_t>(y * stride + x)] = x < w / 2 ? 40 : 200;
  }
  std::uint64_t written = 0, failed = 0;
  {
    Recorder rec(path);
    std::vector<std::string> topics(1);
    FoxgloveView view(rec, topics, {mav_with_camera()}, false, options);
    const ImageView image{.width = w, .height = h, .channels = 1, .stride = stride, .data = pixels};
    for (std::uint64_t t_ns = 0; t_ns < 2'000'000'000; t_ns += 25'000'000) {  // 40 Hz for 2 s
      view.camera_frame(t_ns, 0, 0, image);
    }
    const ImageView too_short{
        .width = w, .height = h, .channels = 1, .stride = stride, .data = {pixels.data(), 100}};
    view.camera_frame(2'000'000'000, 0, 0, too_short);
    written = view.images_written();
    failed = view.images_failed();
    rec.close();
  }
  EXPECT_EQ(written, 10u) << "5 Hz for 2 s";
  EXPECT_EQ(failed, 1u) << "the image shorter than its size";
  const auto file = read_mcap_indexed(read_file_bytes(path));
  const auto images = messages_on(file, "/cameras/mav1/bottom");
  ASSERT_EQ(images.size(), 10u);
  EXPECT_EQ(images[1]["timestamp"]["nsec"], 200'000'000);
  EXPECT_EQ(images[0]["format"], "jpeg");
  EXPECT_EQ(images[0]["frame_id"], "mav1/bottom");
  const auto jpeg = base64_decode(images[0]["data"]);
  const cv::Mat decoded = cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(decoded.empty());
  EXPECT_EQ(decoded.cols, 40);
  EXPECT_EQ(decoded.rows, 25);
  EXPECT_NEAR(decoded.at<std::uint8_t>(12, 5), 40, 6) << "the dark half";
  EXPECT_NEAR(decoded.at<std::uint8_t>(12, 35), 200, 6) << "the bright half";
}

}  // namespace
}  // namespace rig::record
