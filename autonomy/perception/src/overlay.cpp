#include "autonomy/perception/overlay.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace autonomy::perception {
namespace {

enum class Expect { kDark, kWhite, kIgnore };

// Expected class of a point at distance (along, across) in pattern metres.
Expect classify(double x_m, double y_m, const PatternGeometry& p, double band_m) {
  const double r = std::hypot(x_m, y_m);
  const double r_out = p.outer_radius_m();
  const double r_in = r_out - p.line_width_m;
  const double half_w = 0.5 * p.line_width_m;
  auto near = [band_m](double d) { return std::fabs(d) < band_m; };
  if (near(r - r_out) || near(r - r_in)) return Expect::kIgnore;
  if (r > r_out) return Expect::kWhite;
  if (r >= r_in) return Expect::kDark;
  const double ax = std::fabs(x_m), ay = std::fabs(y_m);
  if (near(ax - half_w) || near(ay - half_w)) return Expect::kIgnore;
  return (ax < half_w || ay < half_w) ? Expect::kDark : Expect::kWhite;
}

}  // namespace

OverlayScore overlay_confidence(const BirdsEyeView& view, const Eigen::Vector2d& centre_px,
                                double angle_rad, double scale_px_per_m,
                                const PatternGeometry& pattern, const OverlayEdgeBand& band) {
  OverlayScore score;
  const cv::Mat& img = view.image;
  // White margin inside the platform beyond the ring, at most a third of the ring radius.
  const double margin_m = std::min(0.5 * pattern.platform_side_m - pattern.outer_radius_m(),
                                   pattern.outer_radius_m() / 3);
  const double extent_m = pattern.outer_radius_m() + std::max(0.0, margin_m);
  // Pixels within the band of an edge are mixed and not compared. For thin lines (far
  // patterns, or a pattern that the ring shows smaller than the height input expected) the
  // band shrinks to a share of the line (a third) so that its middle still counts as dark:
  // a fixed 0.9 px band left no dark pixel below 1.8 px.
  const double band_m =
      std::min(band.width_px / scale_px_per_m, pattern.line_width_m * band.max_line_share);
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  const int r_px = static_cast<int>(std::ceil(extent_m * scale_px_per_m));
  std::vector<unsigned char> values;
  std::vector<unsigned char> dark_expected;
  for (int dv = -r_px; dv <= r_px; ++dv) {
    const int v = static_cast<int>(std::lround(centre_px.y())) + dv;
    for (int du = -r_px; du <= r_px; ++du) {
      const int u = static_cast<int>(std::lround(centre_px.x())) + du;
      if (!view.valid(u, v)) continue;
      const double ex = (u - centre_px.x()) / scale_px_per_m;
      const double ey = (v - centre_px.y()) / scale_px_per_m;
      if (std::hypot(ex, ey) > extent_m) continue;
      // Pattern coordinates: rotate by -angle so the cross lies on the axes.
      const Expect e = classify(c * ex + s * ey, -s * ex + c * ey, pattern, band_m);
      if (e == Expect::kIgnore) continue;
      values.push_back(img.at<unsigned char>(v, u));
      dark_expected.push_back(e == Expect::kDark ? 1 : 0);
    }
  }
  long n_dark = 0;
  for (unsigned char d : dark_expected) n_dark += d;
  const long n = static_cast<long>(values.size());
  if (n_dark == 0 || n_dark == n) return score;
  // Threshold at the intensity below which the expected share of pixels lies.
  std::array<long, 256> hist{};
  for (unsigned char v : values) ++hist[v];
  long below = 0;
  int threshold = 0;
  while (threshold < 255 && below + hist[threshold] <= n_dark) below += hist[threshold++];
  long dark_ok = 0, white_ok = 0;
  for (long i = 0; i < n; ++i) {
    const bool dark = values[i] < threshold;
    if (dark_expected[i] && dark) ++dark_ok;
    if (!dark_expected[i] && !dark) ++white_ok;
  }
  score.pixels = static_cast<int>(n);
  score.dark_hits = static_cast<double>(dark_ok) / static_cast<double>(n_dark);
  score.white_hits = static_cast<double>(white_ok) / static_cast<double>(n - n_dark);
  score.confidence = 0.5 * (score.dark_hits + score.white_hits);
  return score;
}

}  // namespace autonomy::perception
