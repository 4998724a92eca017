#pragma once
// Synthetic camera images for the perception tests and benchmark: planar
// objects (the landing pattern, painted lines, rings) on a sandy textured
// ground, projected into a camera by OpenCV's cv::fisheye::projectPoints /
// cv::projectPoints, the independent truth the detector is checked against.
//
// Objects are sampled densely in their own plane (about three samples per
// pixel along each axis), the samples are projected and averaged per pixel;
// the ground texture is drawn in image space (seeded), then the optics blur
// and the sensor noise are added.

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "autonomy/perception/camera_model.hpp"
#include "autonomy/perception/config.hpp"

namespace perception_test {

//! A flat object lying in a horizontal plane.
struct PlanarObject {
  enum class Kind { kLandingPattern, kPaintedLine, kRing };
  Kind kind = Kind::kLandingPattern;   //!< what is drawn
  Eigen::Vector2d centre_ned_m{0, 0};  //!< centre, ground north/east [m]
  double yaw_rad = 0;                  //!< rotation about down [rad]
  double plane_height_m = 0;           //!< plane height above the ground [m]
  // kPaintedLine: a white stripe of length x width; kRing: a dark ring on a
  // white disk (optionally crossed), outer radius and line width.
  double length_m = 5.0;         //!< painted line length [m]
  double width_m = 0.1;          //!< painted line or ring line width [m]
  double outer_radius_m = 0.65;  //!< ring outer radius [m]
  bool crossed = false;          //!< ring carries a cross
  bool ring = true;              //!< the ring is drawn (false: only the cross)
};

//! The landing pattern of `geometry` at `centre` in the pattern plane.
PlanarObject landing_pattern(const autonomy::perception::PatternGeometry& geometry,
                             const Eigen::Vector2d& centre_ned_m, double yaw_rad);

//! The MAV pose: body origin in ground NED and attitude (v_ground = q * v_body).
struct BodyPose {
  Eigen::Vector3d p_ground_body_m{0, 0, -8};                          //!< position, NED [m]
  Eigen::Quaterniond q_ground_body = Eigen::Quaterniond::Identity();  //!< attitude
  //! Height above the ground [m].
  double height_m() const { return -p_ground_body_m.z(); }
};

//! Attitude from yaw, pitch, roll (ZYX, aerospace) [rad].
Eigen::Quaterniond attitude(double roll_rad, double pitch_rad, double yaw_rad);

//! Image rendering options.
struct RenderOptions {
  std::uint64_t seed = 1;      //!< texture and noise seed
  double sand_mean = 150;      //!< ground mean grey level
  double sand_contrast = 28;   //!< low-frequency texture amplitude
  double grain_sigma = 10;     //!< per-pixel grain
  int glints = 2000;           //!< specular sand glints (bright pixels)
  double object_gain = 1.0;    //!< objects' grey levels scaled by this (shade, exposure)
  double blur_sigma_px = 0.6;  //!< optics
  double noise_sigma = 3;      //!< sensor noise
};

//! Renders the objects as seen by `camera` at `pose` into a CV_8UC1 image.
cv::Mat render(const autonomy::perception::CameraModel& camera, const BodyPose& pose,
               const autonomy::perception::PatternGeometry& geometry,
               const std::vector<PlanarObject>& objects, const RenderOptions& options);

//! Pixel of a ground NED point in `camera` at `pose` via OpenCV (x < 0 if not visible).
cv::Point2d project_ground_point(const autonomy::perception::CameraModel& camera,
                                 const BodyPose& pose, const Eigen::Vector3d& p_ground_m);

//! The repository root (HILRIG_SOURCE_DIR, else the source folder of the build).
std::string repository_root();

//! The perception config of the repository (models/autonomy/perception.yaml).
autonomy::perception::PerceptionConfig repository_config();

}  // namespace perception_test
