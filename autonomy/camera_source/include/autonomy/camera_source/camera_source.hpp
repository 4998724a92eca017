#pragma once
// Where the autonomy's images come from, chosen by a URI in its configuration:
//
//   stream://tcp:127.0.0.1:7000        the rig's frame stream (docs/protocols/frame-stream.md)
//   stream://unix:/run/rig/cam0.sock   the same over a Unix socket; ?latest=1 keeps only the newest
//   frame file:///data/run3/bottom           a recorded PNG sequence: frames.csv plus PNG files
//   (?loop=1 repeats) v4l2:///dev/video0                 a real camera through OpenCV's
//   VideoCapture (?format=mono|rgb)
//
// Every backend delivers CameraFrame; a bad URI or an absent device raises
// CameraSourceError whose message names the URI and what is wrong.

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "firmware_bridge/camera/frame_codec.hpp"

namespace autonomy::camera_source {

using firmware_bridge::camera::PixelFormat;

class CameraSourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CameraFrame {
  std::uint16_t camera_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t timestamp_us =
      0;  //!< flight controller clock for stream/file; host clock for v4l2 [us]
  std::uint32_t exposure_us = 0;  //!< 0 when the source does not know
  PixelFormat format = PixelFormat::mono8;
  int width = 0, height = 0, stride = 0;
  std::vector<std::uint8_t> data;  //!< rows top to bottom; rgb8 is red, green, blue
};

struct SourceStats {
  std::uint64_t frames = 0;
  std::uint64_t frames_missed = 0;  //!< sequence gaps seen (stream, file)
  std::uint64_t bad_input = 0;      //!< undecodable bytes, lines or files, skipped
  std::uint64_t reconnects = 0;     //!< stream: connections after the first
};

class CameraSource {
 public:
  virtual ~CameraSource() = default;
  //! Waits up to `timeout` for the next frame; false when none came (or the recording ended).
  virtual bool next(CameraFrame& frame, std::chrono::milliseconds timeout) = 0;
  //! The URI it was opened with.
  virtual const std::string& uri() const = 0;
  virtual SourceStats stats() const = 0;
  //! A descriptor that becomes readable when data arrives, for the caller's poll
  //! loop; -1 when there is none (file sources, v4l2, a stream while disconnected).
  virtual int wait_fd() const { return -1; }
};

//! Opens a source by URI; throws CameraSourceError.
std::unique_ptr<CameraSource> open_camera_source(std::string_view uri);

//! Writes frames as a recording file:// can play back (frames.csv and PNGs in `directory`).
class FrameRecorder {
 public:
  //! Creates `directory` if needed; throws CameraSourceError.
  explicit FrameRecorder(const std::string& directory);
  void write(const CameraFrame& frame);

 private:
  std::string directory_;
  std::size_t count_ = 0;
};

}  // namespace autonomy::camera_source
