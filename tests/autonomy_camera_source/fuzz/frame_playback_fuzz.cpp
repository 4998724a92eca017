// libFuzzer target: the frame playback reader (camera source file://). The
// input is the recording's frames.csv; the folder also holds a small valid
// PNG, "a.png", so that lines naming it reach the image path. The source is
// opened with ?loop=1 and read for a bounded number of frames. Bad lines must
// be skipped and counted; a crash, a sanitizer report or a frame whose size
// disagrees with its pixel buffer is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "autonomy/camera_source/camera_source.hpp"

namespace cs = autonomy::camera_source;

namespace {

std::string make_folder() {
  const std::string folder = "/tmp/hilrig-fuzz-playback-" + std::to_string(::getpid());
  std::filesystem::create_directories(folder);
  const cv::Mat image(4, 6, CV_8UC1, cv::Scalar(128));
  cv::imwrite(folder + "/a.png", image);
  return folder;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string folder = make_folder();
  {
    std::ofstream csv(folder + "/frames.csv", std::ios::binary | std::ios::trunc);
    csv.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  std::unique_ptr<cs::CameraSource> source;
  try {
    source = cs::open_camera_source("file://" + folder + "?loop=1");
  } catch (const cs::CameraSourceError&) {
    return 0;
  }
  cs::CameraFrame frame;
  for (int i = 0; i < 8 && source->next(frame, std::chrono::milliseconds(0)); ++i) {
    const std::size_t expected = static_cast<std::size_t>(frame.stride) * frame.height;
    if (frame.width <= 0 || frame.height <= 0 || frame.data.size() != expected) std::abort();
  }
  return 0;
}
