#pragma once
// The drop box in the picking MAV's colour camera (paper Sec. 4.3): the
// height-scaled bird's-eye image of the box's rim plane (scaled_birds_eye.hpp),
// then DropBoxFinder (line segments, orientation hash, RANSAC over nearly
// perpendicular pairs, rectangle tests). Corners and centre come back relative
// to the body origin in NED.
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>

#include "autonomy/perception/camera_model.hpp"
#include "autonomy/perception/drop_box_finder.hpp"
#include "autonomy/perception/scaled_birds_eye.hpp"

namespace autonomy::perception {

struct DropBoxConfig {
  DropBoxParams finder;
  double rim_height_m = 0.3;  //!< the box's rim above the ground (walls) [m]
  double max_tilt_rad = 0.6;  //!< frames more tilted than this are not searched [rad]
};

struct DropBoxDetection {
  std::array<Eigen::Vector3d, 4> corners_rel_ground_m;  //!< rim corners - body origin, NED [m]
  Eigen::Vector3d p_rel_ground_m;                       //!< rim centre - body origin, NED [m]
  cv::Point2d center_px;                                //!< centre in the source image [px]
  double yaw_ground_rad = 0;  //!< first side's direction from north, mod pi [rad]
  double size_x_m = 0, size_y_m = 0;
  double score = 0;
};

class DropBoxDetector {
 public:
  DropBoxDetector(const CameraModel& camera, DropBoxConfig config);
  //! Searches an RGB or mono image of the camera's size taken at `q_ground_body`,
  //! body `height_m` above the ground.
  std::optional<DropBoxDetection> detect(const cv::Mat& image,
                                         const Eigen::Quaterniond& q_ground_body, double height_m);
  const ScaledBirdsEye& view() const { return view_; }
  //! The finder of the last detect(): its verified() candidates, stats(), edges().
  const DropBoxFinder& finder() const { return finder_; }
  //! Corners of a candidate of the last detect()'s bird's-eye image, rim corner - body
  //! origin, NED [m].
  std::array<Eigen::Vector3d, 4> corners_rel_ground_m(const DropBoxCandidate& c) const;

 private:
  CameraModel camera_;
  DropBoxConfig config_;
  DropBoxFinder finder_;
  ScaledBirdsEyeTransform transform_;
  ScaledBirdsEye view_;
  double below_m_ = 0;  //!< camera above the rim plane in the last detect() [m]
};

//! Reads models/autonomy/drop_box.yaml; throws ParameterError naming file, line and key.
DropBoxConfig load_drop_box_config(const std::filesystem::path& path);

}  // namespace autonomy::perception
