#pragma once
// Fast symmetry detection (paper Sec. 4.1, after Houben 2015): 3x3 Sobel
// gradients; only the top quantile by magnitude (and at least a floor) takes
// part; from each such pixel p a Bresenham walk along the negative gradient
// (towards the dark side) covers the expected line width plus/minus a slack and
// stops at the first pixel q whose gradient is nearly opposite. The midpoint
// (p + q) / 2 is a vote for a line centre, with the line normal from p's gradient.

#include <opencv2/core.hpp>
#include <vector>

namespace autonomy::perception {

//! A line-centre vote: sub-pixel midpoint and unit line normal.
struct SymmetryVote {
  float x_px;  //!< midpoint column [px]
  float y_px;  //!< midpoint row [px]
  float nx;    //!< unit normal of the line, x
  float ny;    //!< unit normal of the line, y
};

//! Parameters of one symmetry pass.
struct SymmetryParams {
  double line_width_px = 3.0;  //!< expected dark line width [px]
  double slack_px = 1.5;       //!< search from width - slack to width + slack [px]
  double quantile = 0.08;      //!< top fraction of gradient magnitudes [1]
  int min_l1 = 60;             //!< magnitude floor, |gx| + |gy| [1]
  double opposite_cos = 0.85;  //!< partner alignment with the reversed gradient [1]
};

//! Owns the gradient buffers so that repeated frames do not allocate.
class SymmetryDetector {
 public:
  //! Appends the votes of `image` (CV_8UC1) to `votes` (cleared first); if
  //! `symmetry_image` is given it receives the vote counts (CV_16UC1).
  void detect(const cv::Mat& image, const SymmetryParams& params, std::vector<SymmetryVote>& votes,
              cv::Mat* symmetry_image = nullptr);
  //! Magnitude threshold chosen in the last call.
  int last_threshold() const { return threshold_; }

 private:
  cv::Mat gx_, gy_;
  std::vector<int> histogram_;
  int threshold_ = 0;
};

}  // namespace autonomy::perception
