#include "autonomy/perception/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

namespace autonomy::perception {
namespace {

constexpr int kMaxL1 = 2 * 4 * 255;  // 3x3 Sobel on 8-bit input

// Histogram of |gx| + |gy| over every other row and column: the quantile is a
// statistic of the whole image and a quarter of the pixels estimate it well.
void magnitude_histogram(const cv::Mat& gx, const cv::Mat& gy, std::vector<int>& hist) {
  hist.assign(kMaxL1 + 1, 0);
  for (int y = 1; y < gx.rows - 1; y += 2) {
    const short* ax = gx.ptr<short>(y);
    const short* ay = gy.ptr<short>(y);
    for (int x = 1; x < gx.cols - 1; x += 2) ++hist[std::abs(ax[x]) + std::abs(ay[x])];
  }
}

inline int l1(const short* ax, const short* ay, int x) {
  return std::abs(ax[x]) + std::abs(ay[x]);
}

int quantile_threshold(const std::vector<int>& hist, double quantile, int floor_l1) {
  long total = 0;
  for (int c : hist) total += c;
  const long keep = static_cast<long>(quantile * static_cast<double>(total));
  long above = 0;
  int t = kMaxL1;
  while (t > 0 && above + hist[t] <= keep) above += hist[t--];
  return std::max(t + 1, floor_l1);
}

}  // namespace

void SymmetryDetector::detect(const cv::Mat& image, const SymmetryParams& params,
                              std::vector<SymmetryVote>& votes, cv::Mat* symmetry_image) {
  votes.clear();
  if (image.empty() || image.type() != CV_8UC1 || image.rows < 3 || image.cols < 3) return;
  cv::spatialGradient(image, gx_, gy_, 3, cv::BORDER_REPLICATE);
  magnitude_histogram(gx_, gy_, histogram_);
  threshold_ = quantile_threshold(histogram_, params.quantile, params.min_l1);
  if (symmetry_image) {
    symmetry_image->create(image.size(), CV_16UC1);
    symmetry_image->setTo(0);
  }
  const float t_min = static_cast<float>(std::max(1.0, params.line_width_px - params.slack_px));
  const float t_max = static_cast<float>(params.line_width_px + params.slack_px);
  const int w = image.cols;
  const int h = image.rows;
  const float cos_opp = static_cast<float>(params.opposite_cos);
  // Locals, not members: the vote vector's writes would otherwise force reloads.
  const int thr = threshold_;
  const short* gx0 = gx_.ptr<short>(0);
  const short* gy0 = gy_.ptr<short>(0);
  const std::size_t stride = gx_.step1();

  for (int y = 1; y < h - 1; ++y) {
    const short* ax = gx0 + y * stride;
    const short* ay = gy0 + y * stride;
    for (int x = 1; x < w - 1; ++x) {
      if (l1(ax, ay, x) < thr) continue;
      const float gxp = ax[x];
      const float gyp = ay[x];
      const float norm_p = std::sqrt(gxp * gxp + gyp * gyp);
      // Walk towards the dark side: along -gradient.
      const float dx = -gxp / norm_p;
      const float dy = -gyp / norm_p;
      const bool x_major = std::fabs(dx) >= std::fabs(dy);
      const float major = x_major ? dx : dy;
      const float minor_per_major = (x_major ? dy : dx) / std::fabs(major);
      const int step = major > 0 ? 1 : -1;
      // Positive values: truncation is floor, truncation of x + 1 - eps is ceil.
      const int k0 = std::max(1, static_cast<int>(t_min * std::fabs(major) + 0.999f));
      const int k1 = static_cast<int>(t_max * std::fabs(major));
      const float half = minor_per_major >= 0 ? 0.5f : -0.5f;  // round half away from zero
      for (int k = k0; k <= k1; ++k) {
        const int off = static_cast<int>(static_cast<float>(k) * minor_per_major + half);
        const int qx = x_major ? x + step * k : x + off;
        const int qy = x_major ? y + off : y + step * k;
        if (qx < 1 || qy < 1 || qx >= w - 1 || qy >= h - 1) break;
        const short* bx = gx0 + qy * stride;
        const short* by = gy0 + qy * stride;
        if (l1(bx, by, qx) < thr) continue;
        const float gxq = bx[qx];
        const float gyq = by[qx];
        const float dot = gxp * gxq + gyp * gyq;
        const float norm_q = std::sqrt(gxq * gxq + gyq * gyq);
        if (dot >= -cos_opp * norm_p * norm_q) continue;
        const float mx = 0.5f * static_cast<float>(x + qx);
        const float my = 0.5f * static_cast<float>(y + qy);
        // Line normal from both edges: p's gradient and q's reversed gradient.
        float nx = gxp / norm_p - gxq / norm_q;
        float ny = gyp / norm_p - gyq / norm_q;
        const float nn = std::sqrt(nx * nx + ny * ny);
        nx /= nn;
        ny /= nn;
        votes.push_back({mx, my, nx, ny});
        if (symmetry_image) {
          auto& cell = symmetry_image->at<unsigned short>(static_cast<int>(my + 0.5f),
                                                          static_cast<int>(mx + 0.5f));
          if (cell < 65535) ++cell;
        }
        break;
      }
    }
  }
}

}  // namespace autonomy::perception
