// stream://: the rig's frame stream through firmware_bridge::camera::FrameClient.
#include <system_error>

#include "backends.hpp"
#include "firmware_bridge/camera/frame_client.hpp"

namespace autonomy::camera_source::detail {

namespace {

using firmware_bridge::camera::Frame;
using firmware_bridge::camera::FrameClient;

class StreamSource final : public CameraSource {
 public:
  StreamSource(std::string uri, const firmware_bridge::transport::DeviceUri& address, bool latest)
      : uri_(std::move(uri)), client_(address), latest_(latest) {}

  bool next(CameraFrame& out, std::chrono::milliseconds timeout) override {
    Frame f;
    const bool got = latest_ ? client_.latest(f, timeout) : client_.next(f, timeout);
    if (!got) return false;
    out.camera_id = f.header.camera_id;
    out.sequence = f.header.sequence;
    out.timestamp_us = f.header.timestamp_us;
    out.exposure_us = f.header.exposure_us;
    out.format = f.header.pixel_format;
    out.width = static_cast<int>(f.header.width);
    out.height = static_cast<int>(f.header.height);
    out.stride = static_cast<int>(f.header.stride);
    out.data = std::move(f.payload);
    ++frames_;
    return true;
  }
  const std::string& uri() const override { return uri_; }
  int wait_fd() const override { return client_.fd(); }
  SourceStats stats() const override {
    SourceStats s;
    s.frames = frames_;
    s.frames_missed = client_.decoder_stats().frames_missed + client_.stats().frames_skipped;
    s.bad_input = client_.decoder_stats().bad_headers;
    s.reconnects = client_.stats().connects > 0 ? client_.stats().connects - 1 : 0;
    return s;
  }

 private:
  std::string uri_;
  FrameClient client_;
  bool latest_;
  std::uint64_t frames_ = 0;
};

}  // namespace

std::unique_ptr<CameraSource> open_stream(const std::string& uri, const std::string& rest,
                                          const std::map<std::string, std::string>&) {
  using firmware_bridge::transport::UriScheme;
  firmware_bridge::transport::DeviceUri address;
  try {
    address = firmware_bridge::transport::parse_device_uri(rest);
  } catch (const std::exception& e) {
    throw CameraSourceError("camera source '" + uri + "': " + e.what());
  }
  if (address.scheme != UriScheme::tcp && address.scheme != UriScheme::unix_socket) {
    throw CameraSourceError("camera source '" + uri +
                            "': expected stream://tcp:HOST:PORT or stream://unix:PATH");
  }
  const auto latest = address.options.find("latest");
  const bool keep_latest = latest != address.options.end() && latest->second == "1";
  return std::make_unique<StreamSource>(uri, address, keep_latest);
}

}  // namespace autonomy::camera_source::detail
