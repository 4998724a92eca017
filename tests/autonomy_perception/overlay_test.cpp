// The overlay confidence on bird's-eye images of the pattern drawn from its geometry by
// area sampling (each pixel the mean of 8x8 samples), at line widths down to one pixel.
#include "autonomy/perception/overlay.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using namespace autonomy::perception;

constexpr unsigned char kDark = 40, kWhite = 220, kSand = 150;
constexpr int kSide_px = 160;

// True where the pattern (ring and cross, cross along the axes) is dark; x, y in metres
// from its centre.
bool dark_at(const PatternGeometry& p, double x_m, double y_m) {
  const double r = std::hypot(x_m, y_m);
  if (r > p.outer_radius_m()) return false;
  if (r >= p.outer_radius_m() - p.line_width_m) return true;
  const double half = 0.5 * p.line_width_m;
  return std::fabs(x_m) < half || std::fabs(y_m) < half;
}

// A view of `scale_px_per_m` with the pattern at `centre_px`, rotated by `angle_rad`, on a
// white platform over sand; every pixel is valid.
BirdsEyeView pattern_view(const PatternGeometry& p, double scale_px_per_m,
                          const Eigen::Vector2d& centre_px, double angle_rad) {
  BirdsEyeView view;
  view.scale_px_per_m = scale_px_per_m;
  view.source_size = {4 * kSide_px, 4 * kSide_px};
  view.map_xy = cv::Mat(kSide_px, kSide_px, CV_16SC2, cv::Scalar(1, 1));
  view.image = cv::Mat(kSide_px, kSide_px, CV_8UC1);
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  constexpr int kSub = 8;
  for (int v = 0; v < kSide_px; ++v) {
    for (int u = 0; u < kSide_px; ++u) {
      double sum = 0;
      for (int j = 0; j < kSub; ++j) {
        for (int i = 0; i < kSub; ++i) {
          const double ex = (u - 0.5 + (i + 0.5) / kSub - centre_px.x()) / scale_px_per_m;
          const double ey = (v - 0.5 + (j + 0.5) / kSub - centre_px.y()) / scale_px_per_m;
          const double px = c * ex + s * ey, py = -s * ex + c * ey;
          const bool platform = std::max(std::fabs(px), std::fabs(py)) < 0.5 * p.platform_side_m;
          sum += !platform ? kSand : dark_at(p, px, py) ? kDark : kWhite;
        }
      }
      view.image.at<unsigned char>(v, u) = static_cast<unsigned char>(sum / (kSub * kSub) + 0.5);
    }
  }
  return view;
}

struct Width {
  double line_px;  // the pattern's line width in the image
};

class OverlayAtLineWidth : public ::testing::TestWithParam<Width> {};

// The pattern is recognised where it is and as it is, however thin its lines (a fixed
// 0.9 px edge band once left no expected-dark pixel below 1.8 px lines).
TEST_P(OverlayAtLineWidth, ThePatternWhereItIsScoresHighAndOffsetOrTurnedLow) {
  const PatternGeometry p;
  const double scale = GetParam().line_px / p.line_width_m;
  const Eigen::Vector2d centre(80.3, 79.6);
  const double angle = 0.2;
  const BirdsEyeView view = pattern_view(p, scale, centre, angle);

  const OverlayScore right = overlay_confidence(view, centre, angle, scale, p);
  EXPECT_GT(right.pixels, 0);
  EXPECT_GE(right.confidence, 0.85) << "dark " << right.dark_hits << " white " << right.white_hits;

  // The cross turned by 45 degrees, or the centre a ring's width away: the lines miss.
  const OverlayScore turned = overlay_confidence(view, centre, angle + M_PI / 4, scale, p);
  EXPECT_LT(turned.confidence, right.confidence - 0.1);
  const Eigen::Vector2d off = centre + Eigen::Vector2d(0.25 * scale, 0.0);
  const OverlayScore shifted = overlay_confidence(view, off, angle, scale, p);
  EXPECT_LT(shifted.confidence, right.confidence - 0.1);
}

INSTANTIATE_TEST_SUITE_P(Widths, OverlayAtLineWidth,
                         ::testing::Values(Width{1.2}, Width{1.5}, Width{1.75}, Width{2.0},
                                           Width{3.0}, Width{5.0}));

TEST(Overlay, SandWithoutAPatternScoresLow) {
  const PatternGeometry p;
  const double scale = 1.75 / p.line_width_m;
  BirdsEyeView view = pattern_view(p, scale, {80, 80}, 0.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> grain(kSand, 25);
  for (int v = 0; v < kSide_px; ++v)
    for (int u = 0; u < kSide_px; ++u)
      view.image.at<unsigned char>(v, u) =
          static_cast<unsigned char>(std::clamp(grain(rng), 0.0, 255.0));
  EXPECT_LT(overlay_confidence(view, {80, 80}, 0.0, scale, p).confidence, 0.6);
}

}  // namespace
