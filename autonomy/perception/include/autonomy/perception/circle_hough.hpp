#pragma once
// Circular Hough transform on the symmetry votes. The radius range is narrow
// (the ring's size in the bird's-eye image is known from the height), and every
// vote knows its line normal, so it only votes along +/- that normal for the
// radii in range instead of over a whole circle.

#include <opencv2/core.hpp>
#include <vector>

#include "autonomy/perception/symmetry.hpp"

namespace autonomy::perception {

//! A circle centre hypothesis.
struct CircleCandidate {
  double x_px = 0;   //!< centre column [px]
  double y_px = 0;   //!< centre row [px]
  double votes = 0;  //!< accumulator value in the 3x3-cell neighbourhood of the peak
};

//! Reusable accumulator; cell size 2 px.
class CircleHough {
 public:
  //! Hypotheses with at least `min_votes`, strongest first, at least `min_separation_px` apart.
  void find(const std::vector<SymmetryVote>& votes, cv::Size image_size, double radius_min_px,
            double radius_max_px, double min_votes, int max_candidates, double min_separation_px,
            std::vector<CircleCandidate>& out);

 private:
  cv::Mat acc_, smooth_;
};

}  // namespace autonomy::perception
