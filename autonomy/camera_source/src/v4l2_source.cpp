// v4l2://: a real camera through OpenCV's VideoCapture (V4L2 backend). The
// device is checked before OpenCV opens it, so an absent camera gives a clear
// message instead of OpenCV's generic warning.
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "backends.hpp"

namespace autonomy::camera_source::detail {

namespace {

class V4l2Source final : public CameraSource {
 public:
  V4l2Source(std::string uri, cv::VideoCapture capture, bool mono)
      : uri_(std::move(uri)), capture_(std::move(capture)), mono_(mono) {}

  bool next(CameraFrame& out, std::chrono::milliseconds) override {
    cv::Mat image;
    if (!capture_.read(image) || image.empty()) {
      ++stats_.bad_input;
      return false;
    }
    cv::Mat pixels;
    if (image.channels() == 1) {
      pixels = mono_ ? image : cv::Mat();
      if (!mono_) cv::cvtColor(image, pixels, cv::COLOR_GRAY2RGB);
    } else {
      cv::cvtColor(image, pixels, mono_ ? cv::COLOR_BGR2GRAY : cv::COLOR_BGR2RGB);
    }
    if (!pixels.isContinuous()) pixels = pixels.clone();
    out.format = mono_ ? PixelFormat::mono8 : PixelFormat::rgb8;
    out.sequence = sequence_++;
    out.timestamp_us =
        static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                       std::chrono::steady_clock::now().time_since_epoch())
                                       .count());
    out.width = pixels.cols;
    out.height = pixels.rows;
    out.stride = pixels.cols * static_cast<int>(pixels.elemSize());
    out.data.assign(pixels.data, pixels.data + static_cast<std::size_t>(out.stride) * out.height);
    ++stats_.frames;
    return true;
  }
  const std::string& uri() const override { return uri_; }
  SourceStats stats() const override { return stats_; }

 private:
  std::string uri_;
  cv::VideoCapture capture_;
  bool mono_;
  std::uint32_t sequence_ = 0;
  SourceStats stats_;
};

}  // namespace

std::unique_ptr<CameraSource> open_v4l2(const std::string& uri, const std::string& rest,
                                        const std::map<std::string, std::string>& options) {
  // v4l2:///dev/video0 or v4l2://0 (the index of /dev/videoN).
  std::string device = rest;
  if (!device.empty() && device.find_first_not_of("0123456789") == std::string::npos)
    device = "/dev/video" + device;
  if (device.empty() || device.front() != '/') {
    throw CameraSourceError("camera source '" + uri + "': expected v4l2:///dev/videoN or v4l2://N");
  }
  const auto format = options.count("format") ? options.at("format") : std::string("rgb");
  if (format != "mono" && format != "rgb") {
    throw CameraSourceError("camera source '" + uri + "': format=" + format +
                            ": expected mono or rgb");
  }
  struct stat st {};
  if (::stat(device.c_str(), &st) != 0) {
    throw CameraSourceError("camera source '" + uri + "': camera device " + device +
                            " is absent (" + std::strerror(errno) + ")");
  }
  if (!S_ISCHR(st.st_mode)) {
    throw CameraSourceError("camera source '" + uri + "': " + device + " is not a video device");
  }
  cv::VideoCapture capture(device, cv::CAP_V4L2);
  if (!capture.isOpened()) {
    throw CameraSourceError("camera source '" + uri + "': OpenCV cannot open " + device +
                            " as a V4L2 camera (busy, or not a capture device)");
  }
  return std::make_unique<V4l2Source>(uri, std::move(capture), format == "mono");
}

}  // namespace autonomy::camera_source::detail
