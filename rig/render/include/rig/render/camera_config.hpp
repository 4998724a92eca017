#pragma once
// A camera as data: lens, mounting pose on the vehicle, pixel format, rate and
// the sensor's imperfections, loaded from models/cameras/*.yaml.
//
// Frames: the vehicle body frame is x forward, y left, z up. The mount gives the
// viewing direction by yaw (about body z), pitch (down is positive, 90 deg looks
// straight down) and roll (about the viewing direction), and the lens's optical
// frame follows OpenCV (x right, y down, z along the view).

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>

#include "rig/render/lens.hpp"

namespace rig::render {

enum class PixelFormat : std::uint16_t { mono8 = 1, rgb8 = 2 };

//! Bytes per pixel of a format.
int bytes_per_pixel(PixelFormat format);

struct CameraMount {
  Eigen::Vector3d p_body_m = Eigen::Vector3d::Zero();  //!< optical centre in the body frame [m]
  Eigen::Matrix3d R_body_camera =
      Eigen::Matrix3d::Identity();  //!< optical frame axes in the body frame
};

//! Builds the body-to-optical rotation from a viewing direction (see the file comment).
Eigen::Matrix3d mount_rotation(double yaw_rad, double pitch_down_rad, double roll_rad);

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

struct CameraConfig {
  std::string name;             //!< e.g. "landing_bottom"
  std::uint16_t camera_id = 0;  //!< id carried in every frame header
  PixelFormat format = PixelFormat::mono8;
  double rate_hz = 40.0;  //!< frame rate [Hz]
  LensModel lens;
  CameraMount mount;
  SensorModel sensor;
};

//! Loads a camera file; `scale` scales the resolution (1 = the file's, 0.25 for quick CI runs).
//! Throws firmware_bridge::params::ParameterError naming file, line and key.
CameraConfig load_camera_config(const std::filesystem::path& path, double scale = 1.0);

}  // namespace rig::render
