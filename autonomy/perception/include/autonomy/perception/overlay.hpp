#pragma once
// Confidence from a synthetic overlay of the pattern (paper Sec. 4.1): the
// pattern is drawn at the found centre, orientation and scale; the region is
// thresholded at the quantile of its intensities that matches the expected
// share of dark pixels; the confidence is the balanced agreement
// (mean of the dark and the white hit ratio), so that a pattern-free region
// scores about 0.5 however its intensities are distributed. Pixels within about
// one pixel of an expected edge do not count (blur, sub-pixel pose).

#include <Eigen/Core>

#include "autonomy/perception/birds_eye.hpp"
#include "autonomy/perception/config.hpp"

namespace autonomy::perception {

//! Overlay agreement and what it was computed from.
struct OverlayScore {
  double confidence = 0;  //!< balanced agreement in [0, 1]
  double dark_hits = 0;   //!< share of expected-dark pixels that are dark [1]
  double white_hits = 0;  //!< share of expected-white pixels that are white [1]
  int pixels = 0;         //!< pixels compared
};

//! Pixels not compared because they straddle an expected edge (DetectorParams).
struct OverlayEdgeBand {
  double width_px = 0.9;            //!< band on each side of an edge [px]
  double max_line_share = 1.0 / 3;  //!< but at most this share of the line width [1]
};

//! Scores the pattern at `centre_px` (bird's-eye), cross direction `angle_rad`,
//! and `scale_px_per_m` (the measured scale, which may differ from the view's).
OverlayScore overlay_confidence(const BirdsEyeView& view, const Eigen::Vector2d& centre_px,
                                double angle_rad, double scale_px_per_m,
                                const PatternGeometry& pattern, const OverlayEdgeBand& band = {});

}  // namespace autonomy::perception
