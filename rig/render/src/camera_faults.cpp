#include "rig/render/camera_faults.hpp"

#include <algorithm>
#include <cmath>

namespace rig::render {

namespace {
constexpr int kCableSegments = 48;

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                           const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}
}  // namespace

double apply_occlusions(Image& image, const std::vector<Occlusion>& occlusions) {
  if (occlusions.empty() || image.width == 0) return 0.0;
  const int w = image.width, h = image.height;
  const int channels = bytes_per_pixel(image.format);
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(w) * h, 0);
  for (const auto& occ : occlusions) {
    // Geometry in pixels (x across, y down), scaled by the image height.
    const Eigen::Vector2d scale(w, h);
    std::vector<Eigen::Vector2d> path;
    if (occ.kind == Occlusion::Kind::cable) {
      for (int i = 0; i <= kCableSegments; ++i) {
        const double t = static_cast<double>(i) / kCableSegments;
        const Eigen::Vector2d q =
            (1 - t) * (1 - t) * occ.p0 + 2 * (1 - t) * t * occ.p1 + t * t * occ.p2;
        path.push_back(q.cwiseProduct(scale));
      }
    } else {
      path.push_back(occ.p0.cwiseProduct(scale));
    }
    const double half = (occ.kind == Occlusion::Kind::cable ? occ.size / 2 : occ.size) * h;
    const double soft = std::max(occ.softness * h, 0.5);
    Eigen::Vector2d lo = path.front(), hi = path.front();
    for (const auto& q : path) {
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    const int x0 = std::max(0, static_cast<int>(lo.x() - half - soft));
    const int x1 = std::min(w - 1, static_cast<int>(hi.x() + half + soft) + 1);
    const int y0 = std::max(0, static_cast<int>(lo.y() - half - soft));
    const int y1 = std::min(h - 1, static_cast<int>(hi.y() + half + soft) + 1);
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d p(x, y);
        double d = 1e18;
        if (path.size() == 1) {
          d = (p - path[0]).norm();
        } else {
          for (std::size_t i = 0; i + 1 < path.size(); ++i)
            d = std::min(d, distance_to_segment(p, path[i], path[i + 1]));
        }
        const double alpha = std::clamp((half + soft / 2 - d) / soft, 0.0, 1.0);
        if (alpha <= 0.0) continue;
        std::uint8_t* px = &image.data[static_cast<std::size_t>(y) * image.stride + x * channels];
        for (int c = 0; c < channels; ++c) {
          px[c] =
              static_cast<std::uint8_t>(std::lround((1 - alpha) * px[c] + alpha * occ.value_dn));
        }
        if (alpha >= 0.5) covered[static_cast<std::size_t>(y) * w + x] = 1;
      }
    }
  }
  const auto count = std::count(covered.begin(), covered.end(), std::uint8_t{1});
  return static_cast<double>(count) / static_cast<double>(covered.size());
}

const Image* CameraFaultFilter::process(Image& fresh, const CameraFaults& faults,
                                        FrameTruth& truth) {
  if (faults.drop) return nullptr;
  if (faults.freeze && have_last_) {
    truth.frozen = true;
    return &last_;
  }
  truth.occluded_fraction = apply_occlusions(fresh, faults.occlusions);
  last_ = fresh;
  have_last_ = true;
  return &last_;
}

}  // namespace rig::render
