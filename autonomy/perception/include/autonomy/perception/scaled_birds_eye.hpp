#pragma once
// The Challenge 3 bird's-eye transform (paper Sec. 4.2): the image is scaled
// down with the height so that an object of shorter side r spans about
// `target_px` pixels,
//
//   s = max(min(target_px * h / (r f), 1), 0.1), rounded to 0.1,
//
// and seen by a virtual camera K_g = s K_c that looks along gravity. For each of
// the ten values of s the undistortion lookup table (virtual pinhole pixel ->
// source pixel) is computed once; per frame only the rotation to the gravity
// frame, a homography, is composed with it (cv::warpPerspective of the table),
// and cv::remap samples the image.
//
// The virtual camera's pixel (u, v) shows the plane point at height h below it
//   (X, Y) = h ((u + offset_u) / f_g, (v + offset_v) / f_g)
// in the ground-aligned frame of ground_frame.hpp; the output is cut to what the
// source image shows of the plane in this attitude.
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "autonomy/perception/ground_frame.hpp"
#include "autonomy/perception/region.hpp"

namespace autonomy::perception {

//! One bird's-eye image and how its pixels map to the plane.
struct ScaledBirdsEye {
  cv::Mat image;          //!< bird's-eye pixels (the source's type)
  cv::Mat valid;          //!< CV_8UC1, 255 where a source pixel exists
  double scale = 1.0;     //!< s
  double focal_px = 1.0;  //!< f_g = s f [px]
  //! Pixel (0, 0) of this image in the unbounded downward view whose pixel (0, 0) looks
  //! straight down: (u + offset_u) / f_g = X / h.
  int offset_u_px = 0, offset_v_px = 0;
  GroundAlignedFrame frame;  //!< the camera's gravity-aligned frame (its height_m is h)

  //! Plane point (aligned frame) of a (sub-)pixel of this image, for a plane at
  //! `plane_height_m` below the camera [m].
  Eigen::Vector2d to_plane(double u, double v, double plane_height_m) const {
    return {plane_height_m * (u + offset_u_px) / focal_px,
            plane_height_m * (v + offset_v_px) / focal_px};
  }
  //! Pixel of this image showing the plane point (aligned frame) at `plane_height_m`.
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& xy_m, double plane_height_m) const {
    return {xy_m.x() * focal_px / plane_height_m - offset_u_px,
            xy_m.y() * focal_px / plane_height_m - offset_v_px};
  }
  //! Pixels per metre on a plane at `plane_height_m` below the camera.
  double px_per_m(double plane_height_m) const { return focal_px / plane_height_m; }
};

class ScaledBirdsEyeTransform {
 public:
  static constexpr int kScales = 10;  //!< s = 0.1, 0.2, ..., 1.0

  //! Precomputes the ten undistortion tables of `camera` (its lens at full resolution).
  //! Each table covers the whole source image undistorted (a barrel lens's corners reach
  //! beyond the pinhole image of the same size).
  explicit ScaledBirdsEyeTransform(const CameraModel& camera);

  //! The paper's s for height `h_m` above the objects and shorter object side `r_m`.
  double scale_for(double h_m, double r_m, double target_px) const;
  //! Index 0..9 of a rounded s.
  static int scale_index(double s);

  //! Transforms `source` (the camera's full-resolution image, any 8-bit type) into `out`
  //! at scale `s` (one of the ten). The output covers what the source shows of the plane
  //! (rays within `max_view_angle_rad` of the vertical); `window` (normalised plane
  //! coordinates X/h, Y/h of the aligned frame) restricts it, for tracking.
  void transform(const cv::Mat& source, const GroundAlignedFrame& frame, double s,
                 ScaledBirdsEye& out, const cv::Rect2d* window = nullptr);
  //! The pixels transform() would produce: x, y are the offsets (offset_u_px, offset_v_px),
  //! width and height the image's size.
  cv::Rect view_rect(const GroundAlignedFrame& frame, double s,
                     const cv::Rect2d* window = nullptr) const;

  const CameraModel& camera() const { return camera_; }
  //! Size of the undistortion table at scale index `k`.
  cv::Size table_size(int k) const { return tables_[k].size(); }

  double max_view_angle_rad = 1.1;  //!< rays flatter than this from the vertical are cut [rad]

 private:
  CameraModel camera_;
  std::array<cv::Mat, kScales> tables_;       //!< CV_32FC2 source pixel per virtual pinhole pixel
  std::array<cv::Matx33d, kScales> K_table_;  //!< the virtual pinhole camera of each table
  std::vector<Eigen::Vector3d> border_rays_;  //!< camera rays of the source image's border
  static constexpr int kNodeStride = 8;       //!< exact mapping every this many pixels [px]
  // Per-frame scratch.
  std::vector<cv::Point2f> nodes_;
  std::vector<unsigned char> ok_;
  cv::Mat map_xy_, map_frac_;
};

}  // namespace autonomy::perception
