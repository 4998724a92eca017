#pragma once
// A camera as both ends see it: lens, mount on the body, resolution (in the
// lens), pixel format, frame rate and the id in frame headers, read from one
// schema, the `camera:` node of models/cameras/<name>.yaml:
//
//   camera:
//     name, camera_id, pixel_format (mono8|rgb8), rate_hz
//     lens:  model (equidistant|radtan), width_px, height_px, fx_px, fy_px, cx_px, cy_px,
//            k1 k2 k3 k4 (equidistant) or k1 k2 p1 p2 k3 (radtan), max_half_angle_deg
//     mount: p_body_m (body FLU), yaw_deg, pitch_down_deg, roll_deg
//     sensor: ...   (the renderer's alone: exposure, noise, vignetting)
//
// The rig renders with it (rig::render::CameraConfig) and the autonomy's
// perception models the same lens with it (models/autonomy/perception.yaml names
// the file instead of repeating the numbers).

#include <cstdint>
#include <filesystem>
#include <string>

#include "firmware_bridge/camera/frame_codec.hpp"
#include "firmware_bridge/camera_model/lens.hpp"
#include "firmware_bridge/camera_model/mount.hpp"

namespace firmware_bridge::params {
class ParameterNode;
}

namespace firmware_bridge::camera_model {

using firmware_bridge::camera::PixelFormat;

//! One camera: what the frames carry and how the lens sees.
struct CameraDescription {
  std::string name;                         //!< e.g. "landing_bottom"
  std::uint16_t camera_id = 0;              //!< id carried in every frame header
  PixelFormat format = PixelFormat::mono8;  //!< pixel format of the frames
  double rate_hz = 40.0;                    //!< frame rate [Hz]
  LensModel lens;                           //!< resolution, intrinsics, distortion, field
  CameraMount mount;                        //!< pose on the body (FLU)
};

//! Reads the `camera:` node of a camera file; `scale` scales the resolution
//! (1 = the file's). Throws firmware_bridge::params::ParameterError naming file, line and key.
CameraDescription load_camera_description(const firmware_bridge::params::ParameterNode& camera,
                                          double scale = 1.0);
//! Same from a file (models/cameras/<name>.yaml).
CameraDescription load_camera_description(const std::filesystem::path& path, double scale = 1.0);

}  // namespace firmware_bridge::camera_model
