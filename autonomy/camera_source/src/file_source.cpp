// file://: plays back a recorded PNG sequence. The folder holds frames.csv,
//   sequence,timestamp_us,camera_id,exposure_us,file
// one line per frame in order, and the PNG files it names (8-bit grey or colour).
// Malformed lines and unreadable images are skipped and counted, never fatal.
#include <charconv>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "backends.hpp"

namespace autonomy::camera_source::detail {

namespace {

struct Entry {
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_us = 0;
  std::uint16_t camera_id = 0;
  std::uint32_t exposure_us = 0;
  std::string file;
};

template <typename T>
bool parse_number(const std::string& text, T& out) {
  const auto* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

bool parse_line(const std::string& line, Entry& e) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) fields.push_back(field);
  if (fields.size() != 5 || fields[4].empty()) return false;
  if (fields[4].find('/') != std::string::npos) return false;  // files stay inside the folder
  e.file = fields[4];
  return parse_number(fields[0], e.sequence) && parse_number(fields[1], e.timestamp_us) &&
         parse_number(fields[2], e.camera_id) && parse_number(fields[3], e.exposure_us);
}

class FileSource final : public CameraSource {
 public:
  FileSource(std::string uri, std::filesystem::path folder, bool loop)
      : uri_(std::move(uri)), folder_(std::move(folder)), loop_(loop) {
    std::ifstream csv(folder_ / "frames.csv");
    if (!csv) {
      throw CameraSourceError("camera source '" + uri_ + "': no frames.csv in " + folder_.string());
    }
    std::string line;
    std::getline(csv, line);  // column names
    while (std::getline(csv, line)) {
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (line.empty()) continue;
      Entry e;
      if (parse_line(line, e)) {
        entries_.push_back(e);
      } else {
        ++stats_.bad_input;
      }
    }
  }

  bool next(CameraFrame& out, std::chrono::milliseconds) override {
    while (true) {
      if (index_ >= entries_.size()) {
        if (!loop_ || entries_.empty() || stats_.frames == 0) return false;
        index_ = 0;
        have_last_ = false;  // a new pass starts its own sequence history
      }
      const Entry& e = entries_[index_++];
      if (!load(e, out)) {
        ++stats_.bad_input;
        continue;
      }
      if (have_last_ && e.sequence > last_sequence_ + 1)
        stats_.frames_missed += e.sequence - last_sequence_ - 1;
      have_last_ = true;
      last_sequence_ = e.sequence;
      ++stats_.frames;
      return true;
    }
  }
  const std::string& uri() const override { return uri_; }
  SourceStats stats() const override { return stats_; }

 private:
  bool load(const Entry& e, CameraFrame& out) const {
    const auto path = folder_ / e.file;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return false;
    const cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
    if (image.empty() || image.depth() != CV_8U) return false;
    cv::Mat pixels;
    switch (image.channels()) {
      case 1:
        pixels = image;
        out.format = PixelFormat::mono8;
        break;
      case 3:
        cv::cvtColor(image, pixels, cv::COLOR_BGR2RGB);
        out.format = PixelFormat::rgb8;
        break;
      case 4:
        cv::cvtColor(image, pixels, cv::COLOR_BGRA2RGB);
        out.format = PixelFormat::rgb8;
        break;
      default:
        return false;
    }
    if (!pixels.isContinuous()) pixels = pixels.clone();
    out.camera_id = e.camera_id;
    out.sequence = e.sequence;
    out.timestamp_us = e.timestamp_us;
    out.exposure_us = e.exposure_us;
    out.width = pixels.cols;
    out.height = pixels.rows;
    out.stride = pixels.cols * static_cast<int>(pixels.elemSize());
    out.data.assign(pixels.data, pixels.data + static_cast<std::size_t>(out.stride) * out.height);
    return true;
  }

  std::string uri_;
  std::filesystem::path folder_;
  bool loop_;
  std::vector<Entry> entries_;
  std::size_t index_ = 0;
  bool have_last_ = false;
  std::uint32_t last_sequence_ = 0;
  SourceStats stats_;
};

}  // namespace

std::unique_ptr<CameraSource> open_file(const std::string& uri, const std::string& rest,
                                        const std::map<std::string, std::string>& options) {
  if (rest.empty() || rest.front() != '/') {
    throw CameraSourceError("camera source '" + uri + "': expected file:///absolute/folder");
  }
  if (!std::filesystem::is_directory(rest)) {
    throw CameraSourceError("camera source '" + uri + "': " + rest + " is not a folder");
  }
  return std::make_unique<FileSource>(uri, rest, option_flag(uri, options, "loop", false));
}

}  // namespace autonomy::camera_source::detail
