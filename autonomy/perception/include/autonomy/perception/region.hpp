#pragma once
// The part of the pattern plane the camera resolves well enough (paper Sec. 4.1):
// a grid of stride k pixels in the source image is unprojected (lens
// undistortion) and mapped onto the plane; a node has enough resolution if the
// pattern, placed there, would span at least rho_min source pixels, i.e. if its
// neighbours lie at most 2 r k / rho_min metres away. Nodes above the horizon
// never count. The rectangle to transform is then searched on a ground grid:
// cells holding a node with enough resolution gain 1, the others cost
// `region_outside_penalty`, and the rectangle of largest total (exact, by
// Kadane's algorithm over all row pairs) is taken. Working on the plane rather
// than in the source image keeps the bird's-eye image free of regions without
// resolution, whichever way the fisheye bends the region in the source image.

#include <vector>

#include "autonomy/perception/config.hpp"
#include "autonomy/perception/ground_frame.hpp"

namespace autonomy::perception {

//! An axis-aligned rectangle in the plane frame [m].
struct PlaneRect {
  double x0_m = 0, y0_m = 0, x1_m = 0, y1_m = 0;  //!< corners [m]
  //! True if the rectangle has no area.
  bool empty() const { return !(x1_m > x0_m && y1_m > y0_m); }
  double width_m() const { return x1_m - x0_m; }
  double height_m() const { return y1_m - y0_m; }
};

//! Result of the resolution analysis of one frame.
struct ResolutionRegion {
  PlaneRect rect;  //!< rectangle to transform (empty: nothing to search)
  double max_pattern_px =
      0.0;  //!< largest source pattern diameter over the nodes with enough resolution [px]
  int nodes_total = 0;     //!< grid nodes
  int nodes_on_plane = 0;  //!< nodes below the horizon and in range
  int nodes_resolved = 0;  //!< nodes with enough resolution
};

//! Computes the region; reuses `scratch` buffers between calls.
class RegionFinder {
 public:
  //! Runs the grid analysis and the rectangle search for one frame.
  ResolutionRegion find(const CameraModel& camera, const GroundAlignedFrame& frame,
                        const PatternGeometry& pattern, const DetectorParams& params);

 private:
  std::vector<cv::Point2d> grid_px_;
  std::vector<Eigen::Vector3d> rays_;
  std::vector<Eigen::Vector2d> plane_;
  std::vector<unsigned char> on_plane_;
};

//! Largest-sum sub-rectangle of a row-major `rows` x `cols` weight grid; returns
//! false when every sum is <= 0. Bounds are inclusive cell indices.
bool max_sum_rectangle(const std::vector<double>& weights, int rows, int cols, int& row0, int& col0,
                       int& row1, int& col1);

}  // namespace autonomy::perception
