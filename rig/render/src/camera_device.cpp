#include "rig/render/camera_device.hpp"

#include <cmath>

namespace rig::render {

namespace fbc = firmware_bridge::camera;

CameraDevice::CameraDevice(const CameraConfig& camera, const GroundAppearance& ground,
                           const firmware_bridge::transport::DeviceUri& address,
                           fbc::FrameServerOptions options, std::uint64_t seed)
    : camera_(camera),
      renderer_(camera_, ground),
      sensor_(camera_, seed),
      server_(address, options) {}

void CameraDevice::plug_in() {
  if (server_.plugged_in()) return;
  server_.plug_in();
  sequence_ = 0;
}

CaptureResult CameraDevice::capture(const Scene& scene, const Pose& vehicle_pose,
                                    std::uint64_t timestamp_us, const CameraDeviceFaults& faults) {
  CaptureResult result;
  if (faults.disconnected) {
    if (server_.listening()) server_.stop();
    return result;  // off the bus: no exposure at all
  }
  if (!server_.listening()) {
    server_.start();
    sequence_ = 0;  // the camera re-enumerates and starts counting again
  }
  sensor_.advance(have_captured_ ? 1.0 / camera_.rate_hz : 0.0);
  have_captured_ = true;
  result.sequence = sequence_++;
  const FrameExposure exposure = sensor_.begin_frame(renderer_.width(), renderer_.height(),
                                                     renderer_.channels(), image_, result.truth);
  result.render = renderer_.render(scene, vehicle_pose, exposure, image_);
  result.truth.glint_pixels = result.render.glint_pixels;
  const Image* out = faults_.process(image_, faults, result.truth);
  if (!out) {
    server_.service();
    return result;
  }
  fbc::FrameHeader h;
  h.camera_id = camera_.camera_id;
  h.pixel_format = static_cast<fbc::PixelFormat>(out->format);
  h.sequence = result.sequence;
  h.width = static_cast<std::uint32_t>(out->width);
  h.height = static_cast<std::uint32_t>(out->height);
  h.stride = static_cast<std::uint32_t>(out->stride);
  h.timestamp_us = timestamp_us;
  h.exposure_us = static_cast<std::uint32_t>(std::lround(result.truth.exposure_s * 1e6));
  h.gain_milli = static_cast<std::uint32_t>(std::lround(result.truth.gain * 1000));
  server_.publish(h, out->data);
  result.published = true;
  result.image = out;
  return result;
}

}  // namespace rig::render
