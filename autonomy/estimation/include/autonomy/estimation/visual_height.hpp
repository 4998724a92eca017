#pragma once
// Visual height correction (paper Sec. 5.3): while the pattern's ring is
// visible, the MAV's height above the ground is the pattern's known height
// above the ground plus the measured height above the pattern; the difference
// to the barometric height is an offset that corrects the barometer, kept when
// the pattern is lost or too close to be measured.
//
// Outliers: the paper saw a spurious detection about 10 cm above the pattern
// shift the estimate just before touchdown. Here a measurement counts only with
// the ring measured, enough confidence and enough distance to the pattern; it
// must lie within gate_m of the median of the last `window` raw offsets; the
// offset then follows with a time constant and a rate limit. One spurious
// value therefore moves nothing, and a real barometer drift, which every
// measurement shares, moves the median and is followed.

#include <deque>

#include "autonomy/estimation/estimation_params.hpp"

namespace autonomy::estimation {

//! One height measurement from a pattern detection.
struct VisualHeightMeasurement {
  double stamp_s = 0;                      //!< image time [s]
  double body_height_above_pattern_m = 0;  //!< from the ring (detection p_rel_ground z) [m]
  double baro_height_m = 0;                //!< barometric height at the image time [m]
  bool ring_measured = false;              //!< the ring was visible enough
  double confidence = 0;                   //!< detection confidence [1]
};

//! What update() did.
enum class HeightUpdate {
  kAccepted = 0,             //!< used
  kWaiting = 1,              //!< kept for the median, no offset yet
  kRejectedNoRing = -1,      //!< ring not measured
  kRejectedConfidence = -2,  //!< confidence too low
  kRejectedTooClose = -3,    //!< pattern too close for a distance
  kRejectedOutlier = -4,     //!< far from the median
  kRejectedInvalid = -5,     //!< non-finite input
};

//! Maintains the barometer offset.
class VisualHeightCorrection {
 public:
  VisualHeightCorrection(VisualHeightParams params, double pattern_height_above_ground_m)
      : params_(params), pattern_height_m_(pattern_height_above_ground_m) {}

  //! Uses one measurement.
  HeightUpdate update(const VisualHeightMeasurement& m);
  //! True once an offset exists.
  bool valid() const { return valid_; }
  //! Offset to add to the barometric height [m].
  double offset_m() const { return offset_m_; }
  //! Barometric height corrected by the offset [m].
  double corrected_height_m(double baro_height_m) const { return baro_height_m + offset_m_; }
  //! Measurements rejected as outliers.
  long outliers() const { return outliers_; }

 private:
  double median() const;

  VisualHeightParams params_;
  double pattern_height_m_;
  std::deque<double> window_;
  bool valid_ = false;
  double offset_m_ = 0;
  double last_s_ = 0;
  long outliers_ = 0;
};

}  // namespace autonomy::estimation
