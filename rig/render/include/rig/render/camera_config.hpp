#pragma once
// A camera as the renderer needs it: the shared camera description (lens,
// mounting pose on the vehicle, pixel format, rate: firmware_bridge/camera_model)
// and the sensor's imperfections, loaded from models/cameras/*.yaml.
//
// Frames: the vehicle body frame is x forward, y left, z up. The mount gives the
// viewing direction by yaw (about body z), pitch (down is positive, 90 deg looks
// straight down) and roll (about the viewing direction), and the lens's optical
// frame follows OpenCV (x right, y down, z along the view).

#include <Eigen/Core>
#include <filesystem>

#include "firmware_bridge/camera/frame_codec.hpp"
#include "firmware_bridge/camera_model/camera_description.hpp"

namespace rig::render {

using firmware_bridge::camera::bytes_per_pixel;
using firmware_bridge::camera::PixelFormat;
using firmware_bridge::camera_model::CameraDescription;
using firmware_bridge::camera_model::CameraMount;
using firmware_bridge::camera_model::LensModel;
using firmware_bridge::camera_model::LensType;
using firmware_bridge::camera_model::mount_rotation;

//! The sensor between the lens and the bytes: exposure, gain, noise, vignetting.
struct SensorModel {
  double exposure_nominal_s = 0.005;  //!< exposure at which the scene's radiance is calibrated [s]
  double exposure_min_s = 0.001;      //!< auto exposure lower limit [s]
  double exposure_max_s = 0.02;       //!< auto exposure upper limit [s]
  double exposure_walk_per_sqrt_s =
      0;              //!< random walk of log exposure (auto exposure hunting) [1/sqrt(s)]
  double gain = 1.0;  //!< analog gain [1]
  double white_balance_walk_per_sqrt_s =
      0;                               //!< random walk of log channel gains (colour) [1/sqrt(s)]
  double white_balance_max_log = 0.2;  //!< bound on |log channel gain| [1]
  double read_noise_dn = 1.0;          //!< read noise standard deviation [DN]
  double shot_noise_dn_per_dn = 0.05;  //!< shot noise variance per DN of signal [DN]
  double vignetting_k1 = 0;   //!< relative gain 1 + k1 r^2 + k2 r^4, r to the half diagonal [1]
  double vignetting_k2 = 0;   //!< see vignetting_k1 [1]
  double black_level_dn = 0;  //!< offset added before quantisation [DN]
};

//! The camera file: the shared description plus the sensor.
struct CameraConfig : CameraDescription {
  SensorModel sensor;  //!< exposure, gain, noise, vignetting
};

//! Loads a camera file; `scale` scales the resolution (1 = the file's, 0.25 for quick CI runs).
//! Throws firmware_bridge::params::ParameterError naming file, line and key.
CameraConfig load_camera_config(const std::filesystem::path& path, double scale = 1.0);

}  // namespace rig::render
