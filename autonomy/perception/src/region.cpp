#include "autonomy/perception/region.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace autonomy::perception {

bool max_sum_rectangle(const std::vector<double>& weights, int rows, int cols, int& row0, int& col0,
                       int& row1, int& col1) {
  double best = 0.0;
  bool found = false;
  std::vector<double> column(static_cast<std::size_t>(cols));
  for (int top = 0; top < rows; ++top) {
    std::fill(column.begin(), column.end(), 0.0);
    for (int bottom = top; bottom < rows; ++bottom) {
      const double* row = &weights[static_cast<std::size_t>(bottom) * cols];
      for (int c = 0; c < cols; ++c) column[c] += row[c];
      // Kadane over the column sums of rows top..bottom.
      double run = 0.0;
      int start = 0;
      for (int c = 0; c < cols; ++c) {
        if (run <= 0.0) {
          run = column[c];
          start = c;
        } else {
          run += column[c];
        }
        if (run > best) {
          best = run;
          found = true;
          row0 = top;
          row1 = bottom;
          col0 = start;
          col1 = c;
        }
      }
    }
  }
  return found;
}

ResolutionRegion RegionFinder::find(const CameraModel& camera, const GroundAlignedFrame& frame,
                                    const PatternGeometry& pattern, const DetectorParams& params) {
  ResolutionRegion out;
  const int k = params.grid_stride_px;
  const int nx = camera.width_px() / k;
  const int ny = camera.height_px() / k;
  if (nx < 2 || ny < 2 || frame.height_m <= 0.0) return out;
  out.nodes_total = nx * ny;
  grid_px_.resize(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i)
      grid_px_[j * nx + i] = cv::Point2d(i * k + 0.5 * k, j * k + 0.5 * k);
  }
  unproject_pixels(camera, grid_px_, rays_);
  plane_.resize(grid_px_.size());
  on_plane_.assign(grid_px_.size(), 0);
  const double min_sin = std::sin(params.min_depression_rad);
  for (std::size_t n = 0; n < grid_px_.size(); ++n) {
    if (rays_[n].isZero()) continue;
    if (!frame.to_plane(rays_[n], min_sin, plane_[n])) continue;
    if (plane_[n].norm() > params.max_range_m) continue;
    on_plane_[n] = 1;
    ++out.nodes_on_plane;
  }
  // Resolution per node from the plane distance to its right and lower neighbours.
  const double diameter_m = pattern.ring_outer_diameter_m;
  std::vector<Eigen::Vector2d> resolved;
  resolved.reserve(grid_px_.size());
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int n = j * nx + i;
      if (!on_plane_[n]) continue;
      // Plane metres per source pixel along the image axes: the columns of the
      // local Jacobian. Its largest singular value is the worst direction
      // (a fisheye compresses radially, which on the diagonals neither image
      // axis alone shows).
      const bool right = i + 1 < nx && on_plane_[n + 1];
      const bool down = j + 1 < ny && on_plane_[n + nx];
      double spacing_m = 0.0;
      if (right && down) {
        const Eigen::Vector2d a = plane_[n + 1] - plane_[n];
        const Eigen::Vector2d b = plane_[n + nx] - plane_[n];
        const double t = a.squaredNorm() + b.squaredNorm();
        const double det = a.x() * b.y() - a.y() * b.x();
        spacing_m = std::sqrt(0.5 * (t + std::sqrt(std::max(0.0, t * t - 4 * det * det))));
      } else if (right) {
        spacing_m = (plane_[n + 1] - plane_[n]).norm();
      } else if (down) {
        spacing_m = (plane_[n + nx] - plane_[n]).norm();
      }
      if (spacing_m <= 0.0) continue;
      const double pattern_px = diameter_m * k / spacing_m;
      if (pattern_px < params.rho_min_px) continue;
      out.max_pattern_px = std::max(out.max_pattern_px, pattern_px);
      resolved.push_back(plane_[n]);
    }
  }
  out.nodes_resolved = static_cast<int>(resolved.size());
  if (resolved.empty()) return out;

  // Ground grid over the bounding box of the resolved nodes. Its cells are no
  // smaller than the largest allowed node spacing, so the resolved part has no holes.
  double x0 = resolved[0].x(), x1 = x0, y0 = resolved[0].y(), y1 = y0;
  for (const auto& p : resolved) {
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y());
    y1 = std::max(y1, p.y());
  }
  const double max_spacing_m = diameter_m * k / params.rho_min_px;
  const double extent = std::max(x1 - x0, y1 - y0);
  const double cell = std::max(max_spacing_m, extent / params.region_max_cells);
  const int cols = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell + 1e-9)));
  const int rows = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell + 1e-9)));
  std::vector<double> weights(static_cast<std::size_t>(rows) * cols,
                              -params.region_outside_penalty);
  for (const auto& p : resolved) {
    const int c = std::min(cols - 1, static_cast<int>((p.x() - x0) / cell));
    const int r = std::min(rows - 1, static_cast<int>((p.y() - y0) / cell));
    weights[static_cast<std::size_t>(r) * cols + c] = 1.0;
  }
  int r0 = 0, c0 = 0, r1 = 0, c1 = 0;
  if (!max_sum_rectangle(weights, rows, cols, r0, c0, r1, c1)) return out;
  // Half a pattern diameter of margin so a pattern centred at the edge stays whole.
  const double margin = 0.5 * diameter_m;
  out.rect.x0_m = x0 + c0 * cell - margin;
  out.rect.x1_m = std::min(x1, x0 + (c1 + 1) * cell) + margin;
  out.rect.y0_m = y0 + r0 * cell - margin;
  out.rect.y1_m = std::min(y1, y0 + (r1 + 1) * cell) + margin;
  return out;
}

}  // namespace autonomy::perception
