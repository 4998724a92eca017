#include "autonomy/perception/symmetry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/imgproc.hpp>

namespace autonomy::perception {
namespace {

constexpr int kMaxL1 = 2 * 4 * 255;  // 3x3 Sobel on 8-bit input

// Magnitudes and their histogram in one pass; the one-pixel border is left at 0.
void magnitudes(const cv::Mat& gx, const cv::Mat& gy, cv::Mat& mag, std::vector<int>& hist) {
  mag.create(gx.size(), CV_16UC1);
  mag.setTo(0);
  hist.assign(kMaxL1 + 1, 0);
  for (int y = 1; y < gx.rows - 1; ++y) {
    const short* ax = gx.ptr<short>(y);
    const short* ay = gy.ptr<short>(y);
    unsigned short* m = mag.ptr<unsigned short>(y);
    for (int x = 1; x < gx.cols - 1; ++x) {
      const int l1 = std::abs(ax[x]) + std::abs(ay[x]);
      m[x] = static_cast<unsigned short>(l1);
      ++hist[l1];
    }
  }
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
  magnitudes(gx_, gy_, mag_, histogram_);
  threshold_ = quantile_threshold(histogram_, params.quantile, params.min_l1);
  if (symmetry_image) {
    symmetry_image->create(image.size(), CV_16UC1);
    symmetry_image->setTo(0);
  }
  const double t_min = std::max(1.0, params.line_width_px - params.slack_px);
  const double t_max = params.line_width_px + params.slack_px;
  const int w = image.cols;
  const int h = image.rows;
  const float cos_opp = static_cast<float>(params.opposite_cos);

  for (int y = 1; y < h - 1; ++y) {
    const unsigned short* m = mag_.ptr<unsigned short>(y);
    const short* ax = gx_.ptr<short>(y);
    const short* ay = gy_.ptr<short>(y);
    for (int x = 1; x < w - 1; ++x) {
      if (m[x] < threshold_) continue;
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
      const int k0 = std::max(1, static_cast<int>(std::ceil(t_min * std::fabs(major))));
      const int k1 = static_cast<int>(std::floor(t_max * std::fabs(major)));
      for (int k = k0; k <= k1; ++k) {
        const int off = static_cast<int>(std::lround(k * minor_per_major));
        const int qx = x_major ? x + step * k : x + off;
        const int qy = x_major ? y + off : y + step * k;
        if (qx < 1 || qy < 1 || qx >= w - 1 || qy >= h - 1) break;
        if (mag_.at<unsigned short>(qy, qx) < threshold_) continue;
        const float gxq = gx_.at<short>(qy, qx);
        const float gyq = gy_.at<short>(qy, qx);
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
          auto& cell = symmetry_image->at<unsigned short>(static_cast<int>(std::lround(my)),
                                                          static_cast<int>(std::lround(mx)));
          if (cell < 65535) ++cell;
        }
        break;
      }
    }
  }
}

}  // namespace autonomy::perception
