#include "autonomy/perception/birds_eye.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace autonomy::perception {
namespace {

// Source position of a pixel without a source pixel: far enough outside that
// every bilinear tap reads the border fill.
constexpr short kOutside = -16;

// Fills one node cell (corners a b / c d in INTER_TAB_SIZE fixed point) of the maps.
void fill_cell(const cv::Point2f& a, const cv::Point2f& b, const cv::Point2f& c,
               const cv::Point2f& d, int u0, int v0, int w, int h, int s, cv::Mat& map_xy,
               cv::Mat& map_frac) {
  constexpr int kTab = cv::INTER_TAB_SIZE;
  const float inv = 1.0f / static_cast<float>(s);
  for (int dv = 0; dv < h; ++dv) {
    const float fy = static_cast<float>(dv) * inv;
    const float lx = (a.x + (c.x - a.x) * fy) * kTab, ly = (a.y + (c.y - a.y) * fy) * kTab;
    const float rx = (b.x + (d.x - b.x) * fy) * kTab, ry = (b.y + (d.y - b.y) * fy) * kTab;
    const float sx = (rx - lx) * inv, sy = (ry - ly) * inv;
    cv::Vec2s* xy = map_xy.ptr<cv::Vec2s>(v0 + dv) + u0;
    unsigned short* frac = map_frac.ptr<unsigned short>(v0 + dv) + u0;
    for (int du = 0; du < w; ++du) {
      const int ix = static_cast<int>(lx + sx * static_cast<float>(du) + 0.5f);
      const int iy = static_cast<int>(ly + sy * static_cast<float>(du) + 0.5f);
      xy[du] = cv::Vec2s(static_cast<short>(ix >> cv::INTER_BITS),
                         static_cast<short>(iy >> cv::INTER_BITS));
      frac[du] = static_cast<unsigned short>((iy & (kTab - 1)) * kTab + (ix & (kTab - 1)));
    }
  }
}

void fill_outside(int u0, int v0, int w, int h, cv::Mat& map_xy, cv::Mat& map_frac) {
  for (int dv = 0; dv < h; ++dv) {
    cv::Vec2s* xy = map_xy.ptr<cv::Vec2s>(v0 + dv) + u0;
    unsigned short* frac = map_frac.ptr<unsigned short>(v0 + dv) + u0;
    std::fill(xy, xy + w, cv::Vec2s(kOutside, kOutside));
    std::fill(frac, frac + w, 0);
  }
}

}  // namespace

void fill_remap_from_nodes(const std::vector<cv::Point2f>& nodes,
                           const std::vector<unsigned char>& ok, int nu, int nv, int s, int width,
                           int height, cv::Mat& map_xy, cv::Mat& map_frac) {
  map_xy.create(height, width, CV_16SC2);
  map_frac.create(height, width, CV_16UC1);
  for (int j = 0; j + 1 < nv; ++j) {
    const int v0 = j * s;
    const int h = std::min(s, height - v0);
    if (h <= 0) break;
    for (int i = 0; i + 1 < nu; ++i) {
      const int u0 = i * s;
      const int w = std::min(s, width - u0);
      if (w <= 0) break;
      const int a = j * nu + i, b = a + 1, c = a + nu, d = c + 1;
      if (ok[a] && ok[b] && ok[c] && ok[d]) {
        fill_cell(nodes[a], nodes[b], nodes[c], nodes[d], u0, v0, w, h, s, map_xy, map_frac);
      } else {
        fill_outside(u0, v0, w, h, map_xy, map_frac);
      }
    }
  }
}

void render_birds_eye(const cv::Mat& source, const CameraModel& camera,
                      const GroundAlignedFrame& frame, const PlaneRect& rect, double scale_px_per_m,
                      int node_stride_px, BirdsEyeView& out, unsigned char fill) {
  out.scale_px_per_m = scale_px_per_m;
  out.x0_m = rect.x0_m;
  out.y0_m = rect.y0_m;
  out.source_size = source.size();
  const int width = std::max(1, static_cast<int>(std::lround(rect.width_m() * scale_px_per_m)));
  const int height = std::max(1, static_cast<int>(std::lround(rect.height_m() * scale_px_per_m)));
  const int s = std::max(1, node_stride_px);
  const int nu = (width - 1) / s + 2;  // nodes at u = 0, s, ..., >= width - 1
  const int nv = (height - 1) / s + 2;

  std::vector<cv::Point3d> rays(static_cast<std::size_t>(nu) * nv);
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const Eigen::Vector2d p = out.to_plane(i * s, j * s);
      const Eigen::Vector3d c = frame.to_camera(p.x(), p.y());
      rays[j * nu + i] = cv::Point3d(c.x(), c.y(), c.z());
    }
  }
  std::vector<cv::Point2d> nodes_d;
  project_points(camera, rays, nodes_d);
  // A cell is interpolated only if its four nodes are on the lens and near the
  // image (the fixed-point map must not overflow 16 bits).
  const double lim_x = camera.width_px() + 4.0 * s, lim_y = camera.height_px() + 4.0 * s;
  std::vector<cv::Point2f> nodes(nodes_d.size());
  std::vector<unsigned char> ok(nodes_d.size());
  for (std::size_t n = 0; n < nodes_d.size(); ++n) {
    const cv::Point2d& p = nodes_d[n];
    ok[n] = p.x > -4.0 * s && p.y > -4.0 * s && p.x < lim_x && p.y < lim_y;
    nodes[n] = cv::Point2f(static_cast<float>(p.x), static_cast<float>(p.y));
  }

  fill_remap_from_nodes(nodes, ok, nu, nv, s, width, height, out.map_xy, out.map_frac);
  cv::remap(source, out.image, out.map_xy, out.map_frac, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar(fill));
}

}  // namespace autonomy::perception
