#include "autonomy/camera_source/camera_source.hpp"

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "backends.hpp"

namespace autonomy::camera_source {

namespace detail {
bool option_flag(const std::string& uri, const std::map<std::string, std::string>& options,
                 const std::string& key, bool fallback) {
  const auto it = options.find(key);
  if (it == options.end()) return fallback;
  if (it->second == "1" || it->second == "true" || it->second == "yes") return true;
  if (it->second == "0" || it->second == "false" || it->second == "no") return false;
  throw CameraSourceError("camera source '" + uri + "': option " + key + "=" + it->second +
                          ": expected 1 or 0");
}
}  // namespace detail

std::unique_ptr<CameraSource> open_camera_source(std::string_view text) {
  const std::string uri(text);
  const auto sep = uri.find("://");
  if (sep == std::string::npos) {
    throw CameraSourceError("camera source '" + uri + "': expected stream://, file:// or v4l2://");
  }
  const std::string scheme = uri.substr(0, sep);
  std::string rest = uri.substr(sep + 3);
  std::map<std::string, std::string> options;
  if (const auto q = rest.find('?'); q != std::string::npos && scheme != "stream") {
    std::string query = rest.substr(q + 1);
    rest = rest.substr(0, q);
    std::size_t start = 0;
    while (start <= query.size()) {
      const auto amp = query.find('&', start);
      const std::string item =
          query.substr(start, amp == std::string::npos ? std::string::npos : amp - start);
      const auto eq = item.find('=');
      if (item.empty() || eq == std::string::npos) {
        throw CameraSourceError("camera source '" + uri + "': option '" + item +
                                "': expected key=value");
      }
      options[item.substr(0, eq)] = item.substr(eq + 1);
      if (amp == std::string::npos) break;
      start = amp + 1;
    }
  }
  if (scheme == "stream") return detail::open_stream(uri, rest, options);
  if (scheme == "file") return detail::open_file(uri, rest, options);
  if (scheme == "v4l2") return detail::open_v4l2(uri, rest, options);
  throw CameraSourceError("camera source '" + uri + "': unknown scheme '" + scheme +
                          "', expected stream, file or v4l2");
}

FrameRecorder::FrameRecorder(const std::string& directory) : directory_(directory) {
  std::error_code ec;
  std::filesystem::create_directories(directory_, ec);
  if (ec) throw CameraSourceError("recording folder '" + directory_ + "': " + ec.message());
  std::ofstream csv(std::filesystem::path(directory_) / "frames.csv", std::ios::trunc);
  if (!csv)
    throw CameraSourceError("recording folder '" + directory_ + "': cannot write frames.csv");
  csv << "sequence,timestamp_us,camera_id,exposure_us,file\n";
}

void FrameRecorder::write(const CameraFrame& frame) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06zu.png", count_++);
  const int type = frame.format == PixelFormat::rgb8 ? CV_8UC3 : CV_8UC1;
  cv::Mat image(frame.height, frame.width, type, const_cast<std::uint8_t*>(frame.data.data()),
                static_cast<std::size_t>(frame.stride));
  cv::Mat out;
  if (type == CV_8UC3) {
    cv::cvtColor(image, out, cv::COLOR_RGB2BGR);  // PNG files hold BGR in OpenCV's order
  } else {
    out = image;
  }
  const auto path = std::filesystem::path(directory_) / name;
  if (!cv::imwrite(path.string(), out)) throw CameraSourceError("cannot write " + path.string());
  std::ofstream csv(std::filesystem::path(directory_) / "frames.csv", std::ios::app);
  csv << frame.sequence << ',' << frame.timestamp_us << ',' << frame.camera_id << ','
      << frame.exposure_us << ',' << name << '\n';
}

}  // namespace autonomy::camera_source
