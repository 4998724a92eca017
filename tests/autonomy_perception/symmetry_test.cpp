// Symmetry votes on drawn lines: centred on dark lines of the expected width,
// absent at single edges and at lines of another width.
#include "autonomy/perception/symmetry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace {

using namespace autonomy::perception;

// A dark line of `width` through (cx, cy) at angle `a`, drawn analytically with
// 4x4 supersampling, on white with seeded noise.
cv::Mat line_image(double width, double a, double cx, double cy, bool step_only) {
  cv::Mat img(200, 200, CV_8UC1);
  const double nx = -std::sin(a), ny = std::cos(a);
  for (int v = 0; v < img.rows; ++v) {
    for (int u = 0; u < img.cols; ++u) {
      double sum = 0;
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 4; ++j) {
          const double d =
              (u + (i + 0.5) / 4 - 0.5 - cx) * nx + (v + (j + 0.5) / 4 - 0.5 - cy) * ny;
          const bool dark = step_only ? d > 0 : std::fabs(d) < 0.5 * width;
          sum += dark ? 30 : 230;
        }
      }
      img.at<unsigned char>(v, u) = static_cast<unsigned char>(sum / 16);
    }
  }
  cv::Mat noise(img.size(), CV_8UC1);
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::NORMAL, 0, 4);
  cv::Mat out;
  cv::add(img, noise, out, cv::noArray(), CV_8UC1);
  cv::GaussianBlur(out, out, cv::Size(0, 0), 0.6);
  return out;
}

SymmetryParams params(double width) {
  SymmetryParams p;
  p.line_width_px = width;
  p.slack_px = 1.6;
  p.quantile = 0.08;
  p.min_l1 = 60;
  p.opposite_cos = 0.85;
  return p;
}

TEST(Symmetry, VotesLieOnTheCentreLineWithItsNormal) {
  SymmetryDetector sym;
  for (double width : {2.3, 3.0, 4.5}) {
    for (double a : {0.0, 0.4, 1.1, 2.0}) {
      const double cx = 100.3, cy = 99.6;
      const cv::Mat img = line_image(width, a, cx, cy, false);
      std::vector<SymmetryVote> votes;
      cv::Mat symmetry;
      sym.detect(img, params(width), votes, &symmetry);
      const double nx = -std::sin(a), ny = std::cos(a);
      ASSERT_GT(votes.size(), 200u) << "width " << width << " angle " << a;
      double mean = 0, worst_normal = 1;
      for (const auto& v : votes) {
        mean += (v.x_px - cx) * nx + (v.y_px - cy) * ny;
        worst_normal = std::min(worst_normal, std::fabs(v.nx * nx + v.ny * ny));
      }
      mean /= static_cast<double>(votes.size());
      EXPECT_LT(std::fabs(mean), 0.3) << "width " << width << " angle " << a;
      EXPECT_GT(worst_normal, std::cos(0.3)) << "width " << width << " angle " << a;
      EXPECT_GT(cv::sum(symmetry)[0], 0.9 * static_cast<double>(votes.size()));
    }
  }
}

TEST(Symmetry, NoVotesAtAnEdgeOrAtALineOfAnotherWidth) {
  SymmetryDetector sym;
  std::vector<SymmetryVote> votes;
  sym.detect(line_image(0, 0.7, 100, 100, true), params(3.0), votes);
  EXPECT_EQ(votes.size(), 0u) << "a single edge has no partner";
  sym.detect(line_image(12.0, 0.7, 100, 100, false), params(3.0), votes);
  EXPECT_EQ(votes.size(), 0u) << "a 12 px line is not a 3 px line";
  // A bright line on dark ground: gradients point the other way.
  cv::Mat inverted = 255 - line_image(3.0, 0.7, 100, 100, false);
  sym.detect(inverted, params(3.0), votes);
  EXPECT_EQ(votes.size(), 0u) << "only dark lines vote";
}

}  // namespace
