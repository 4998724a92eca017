#include "autonomy/perception/circle_hough.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace autonomy::perception {
namespace {
constexpr int kCell = 2;  // accumulator cell [px]
}

void CircleHough::find(const std::vector<SymmetryVote>& votes, cv::Size image_size,
                       double radius_min_px, double radius_max_px, double min_votes,
                       int max_candidates, double min_separation_px,
                       std::vector<CircleCandidate>& out) {
  out.clear();
  const int cols = image_size.width / kCell + 1;
  const int rows = image_size.height / kCell + 1;
  acc_.create(rows, cols, CV_32FC1);
  acc_.setTo(0);
  const int r0 = std::max(1, static_cast<int>(std::floor(radius_min_px)));
  const int r1 = std::max(r0, static_cast<int>(std::ceil(radius_max_px)));
  const float inv_cell = 1.0f / kCell;
  for (const SymmetryVote& v : votes) {
    for (int r = r0; r <= r1; ++r) {
      for (int sign = -1; sign <= 1; sign += 2) {
        const float cx = v.x_px + static_cast<float>(sign * r) * v.nx;
        const float cy = v.y_px + static_cast<float>(sign * r) * v.ny;
        const int i = static_cast<int>(cx * inv_cell + 0.5f);
        const int j = static_cast<int>(cy * inv_cell + 0.5f);
        if (i < 0 || j < 0 || i >= cols || j >= rows || cx < 0 || cy < 0) continue;
        acc_.at<float>(j, i) += 1.0f;
      }
    }
  }
  cv::boxFilter(acc_, smooth_, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false,
                cv::BORDER_CONSTANT);
  std::vector<CircleCandidate> peaks;
  for (int j = 1; j < rows - 1; ++j) {
    const float* up = smooth_.ptr<float>(j - 1);
    const float* mid = smooth_.ptr<float>(j);
    const float* down = smooth_.ptr<float>(j + 1);
    for (int i = 1; i < cols - 1; ++i) {
      const float c = mid[i];
      if (c < min_votes) continue;
      if (c < mid[i - 1] || c < mid[i + 1] || c < up[i - 1] || c < up[i] || c < up[i + 1] ||
          c < down[i - 1] || c < down[i] || c < down[i + 1]) {
        continue;
      }
      // Centroid of the raw accumulator over the 3x3 cells for a finer centre.
      double sx = 0, sy = 0, sw = 0;
      for (int dj = -1; dj <= 1; ++dj) {
        for (int di = -1; di <= 1; ++di) {
          const double wgt = acc_.at<float>(j + dj, i + di);
          sx += wgt * (i + di);
          sy += wgt * (j + dj);
          sw += wgt;
        }
      }
      peaks.push_back({kCell * sx / sw, kCell * sy / sw, c});
    }
  }
  std::sort(peaks.begin(), peaks.end(),
            [](const CircleCandidate& a, const CircleCandidate& b) { return a.votes > b.votes; });
  const double sep2 = min_separation_px * min_separation_px;
  for (const auto& p : peaks) {
    bool near = false;
    for (const auto& o : out) {
      const double dx = o.x_px - p.x_px, dy = o.y_px - p.y_px;
      if (dx * dx + dy * dy < sep2) near = true;
    }
    if (near) continue;
    out.push_back(p);
    if (static_cast<int>(out.size()) >= max_candidates) break;
  }
}

}  // namespace autonomy::perception
