#pragma once
// The bird's-eye image of a plane rectangle (paper Eq. 2-3): pixel (u, v) shows
// the plane point (x0 + u / s, y0 + v / s), s = K_g scale [px/m]. The source pixel
// of each bird's-eye pixel comes from the exact lens projection (OpenCV) on a
// node grid of `map_node_stride_px`, bilinear in between, written straight into
// cv::remap's fixed-point map format, and cv::remap samples the image. Only the
// rectangle is ever computed.

#include <opencv2/core.hpp>
#include <vector>

#include "autonomy/perception/ground_frame.hpp"
#include "autonomy/perception/region.hpp"

namespace autonomy::perception {

//! A bird's-eye image and its mapping to the plane and to the source image.
struct BirdsEyeView {
  cv::Mat image;                //!< CV_8UC1 bird's-eye image
  cv::Mat map_xy;               //!< CV_16SC2 integer source pixel per bird's-eye pixel (cv::remap)
  cv::Mat map_frac;             //!< CV_16UC1 sub-pixel part, cv::INTER_TAB_SIZE steps (cv::remap)
  cv::Size source_size;         //!< source image size
  double scale_px_per_m = 1.0;  //!< K_g scale s [px/m]
  double x0_m = 0.0;            //!< plane x of pixel column 0 [m]
  double y0_m = 0.0;            //!< plane y of pixel row 0 [m]

  //! Plane point of a (sub-)pixel [m].
  Eigen::Vector2d to_plane(double u, double v) const {
    return {x0_m + u / scale_px_per_m, y0_m + v / scale_px_per_m};
  }
  //! Bird's-eye pixel of a plane point.
  Eigen::Vector2d to_pixel(double x_m, double y_m) const {
    return {(x_m - x0_m) * scale_px_per_m, (y_m - y0_m) * scale_px_per_m};
  }
  //! True if the pixel shows a part of the source image.
  bool valid(int u, int v) const {
    if (u < 0 || v < 0 || u >= map_xy.cols || v >= map_xy.rows) return false;
    const cv::Vec2s p = map_xy.at<cv::Vec2s>(v, u);
    return p[0] >= 0 && p[1] >= 0 && p[0] < source_size.width - 1 && p[1] < source_size.height - 1;
  }
};

//! Fills cv::remap's fixed-point maps (CV_16SC2 and CV_16UC1, width x height) from the
//! source positions at nodes every `stride_px` pixels (nu x nv, row-major, covering the
//! image); cells with a node not `ok` get no source (they read the border).
void fill_remap_from_nodes(const std::vector<cv::Point2f>& nodes,
                           const std::vector<unsigned char>& ok, int nu, int nv, int stride_px,
                           int width, int height, cv::Mat& map_xy, cv::Mat& map_frac);

//! Builds the view of `rect` at `scale_px_per_m`; reuses the buffers of `out`.
//! Pixels without a source pixel are filled with `fill` (mid grey, no edge pairs).
void render_birds_eye(const cv::Mat& source, const CameraModel& camera,
                      const GroundAlignedFrame& frame, const PlaneRect& rect, double scale_px_per_m,
                      int node_stride_px, BirdsEyeView& out, unsigned char fill = 128);

}  // namespace autonomy::perception
