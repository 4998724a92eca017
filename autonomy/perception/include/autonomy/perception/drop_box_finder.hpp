#pragma once
// Challenge 3 drop-box detector (paper Sec. "Drop Box Detection"): in a metric
// bird's-eye image, the Hough transform of the (colour) gradient image yields
// line segments; a hash table keyed on segment orientation (mod pi) pairs only
// approximately perpendicular segments; each pair's corner and the known box
// size give a rectangle hypothesis, which is verified against the oriented edge
// image (support along all four sides), refined by least-squares line fits to
// sub-pixel edge points and tested for rectangularity, aspect ratio and size.
// The box colour is not assumed uniform: only edges are used, with their
// orientation but not their polarity. Given where the camera was (DropBoxView),
// each side is then put on the rim rather than on the foot of its wall, which
// appears nearer the nadir (docs/perception-challenge3.md, "Rim or foot").
//
// Image coordinates: u (column, +right), v (row, +down), pixel centres at
// integers. "Counter-clockwise" means as the image is displayed (v down), i.e.
// the shoelace sum over (u, v) is negative.

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace firmware_bridge::params {
class ParameterNode;
}

namespace autonomy::perception {

//! Tunables of the drop-box detector (models/autonomy/drop_box.yaml).
struct DropBoxParams {
  // The box.
  double size_x_m = 1.0;  //!< box side reported first (its yaw) [m]
  double size_y_m = 1.0;  //!< the other side [m]
  //! Bird's-eye density the caller should provide: shorter box side in pixels [px].
  double target_box_px = 48.0;
  double size_tolerance = 0.2;               //!< allowed relative error of each measured side [1]
  double aspect_tolerance = 0.1;             //!< allowed relative error of the long/short ratio [1]
  double perpendicular_tolerance_deg = 8.0;  //!< segment pairs, side refits: 90 deg +/- this [deg]
  double corner_angle_tolerance_deg = 4.0;   //!< refined rectangle: corners 90 deg +/- this [deg]
  double min_box_px = 12.0;  //!< shorter box side below which nothing is searched [px]

  // Gradient and edges.
  double blur_sigma_px = 1.0;               //!< Gaussian pre-smoothing [px] (0: none)
  double canny_low = 40.0;                  //!< Canny hysteresis low threshold (L2, 3x3 Sobel) [1]
  double canny_high = 90.0;                 //!< Canny hysteresis high threshold [1]
  double mask_border_px = 3.0;              //!< edges this close to invalid pixels are ignored [px]
  double orientation_tolerance_deg = 20.0;  //!< edge gradient vs side normal [deg]

  // Hough segments and the orientation hash table.
  double hough_threshold_share = 0.25;      //!< accumulator votes, share of the shorter side [1]
  double min_segment_share = 0.3;           //!< shortest segment, share of the shorter side [1]
  double max_line_gap_px = 3.0;             //!< HoughLinesP gap bridged [px]
  int max_segments = 300;                   //!< longest segments kept [1]
  double orientation_bin_deg = 5.0;         //!< hash-table bin width [deg]
  double max_corner_gap_share = 0.5;        //!< segment end to corner, share of its side [1]
  double max_corner_overshoot_share = 0.1;  //!< segment beyond its corner, share of side [1]

  // RANSAC-like sampling and verification.
  int max_pairs = 1500;                 //!< segment pairs tested (all if fewer) [1]
  std::uint64_t seed = 1;               //!< RNG seed, reset on every call [1]
  double corner_margin_px = 2.0;        //!< side ends skipped when testing support [px]
  double near_side_band_px = 3.0;       //!< search band around a seed segment's line [px]
  double far_side_extra_band_px = 3.0;  //!< far sides: size_tolerance * side plus this [px]
  double verify_band_px = 1.5;          //!< support band around a refined side [px]
  double max_refit_shift_px = 1.5;      //!< a side refit may move this far at its ends [px]
  double min_side_support = 0.6;        //!< share of each side's samples with an edge [1]
  double min_score = 0.75;              //!< share of the whole perimeter with an edge [1]
  double min_visible_share = 0.6;       //!< share of each side that must be valid pixels [1]
  double extension_start_share = 0.1;   //!< extension test starts this far past a corner [1]
  double extension_end_share = 0.4;     //!< and ends here (shares of the side) [1]
  double max_extension_support = 0.5;   //!< an end with more support "continues" [1]
  int max_extended_ends = 4;            //!< of 8 ends; more: a line grid, not a box [1]

  // Choice among overlapping candidates: the outermost, unless it only adds a band of ground
  // to a smaller one: a shadow (the ground outside, darker, same hue) or a strip running on
  // past the corners (a painted line along the box).
  double nested_score_margin = 0.1;  //!< candidates this close to the best score compete [1]
  double shadow_probe_px = 2.5;      //!< the ground ring starts this far outside a side [px]
  double shadow_min_ratio = 0.3;     //!< band/ground colour ratio of a shadow, least [1]
  double shadow_max_ratio = 0.85;    //!< and most [1]
  double shadow_max_spread = 0.15;   //!< largest difference of the channels' ratios [1]
  //! A band whose colour runs on past the corners within this is a strip on the ground [1].
  double strip_max_difference = 25.0;
  //! A band beside a side facing the nadir is that wall's outer face if its width is the
  //! parallax DropBoxView predicts to within this [px].
  double wall_face_tolerance_px = 1.5;
  // Rim or foot (with a DropBoxView): when edges do not tell, the colour of the bands.
  double face_edge_margin_px = 1.0;  //!< bands start and end this far from edges [px]
  double face_probe_px = 3.0;        //!< width of the strip compared beyond a band [px]
  double face_min_contrast = 6.0;    //!< a wall face differs from beyond by this (8-bit) [1]
  double face_contrast_ratio = 2.0;  //!< and this many times the other band's contrast [1]
  //! A rim/foot choice against the edges' or colours' evidence costs this much relative
  //! size error (the size decides between faint evidence and a clear size mismatch) [1].
  double face_evidence_share = 0.03;
};

//! Where the camera was, for the parallax of the box's walls. The bird's-eye image shows
//! the rim's plane; a wall's foot, lower, appears displaced towards the camera's nadir by
//! `wall_parallax` times the rim's distance from it. A wall facing the nadir shows its
//! outer face outside the rim as a band of that width, whose outer edge (the foot on the
//! ground) is not the box's outline.
struct DropBoxView {
  cv::Point2d nadir_px;      //!< the point of the image straight below the camera [px]
  double wall_parallax = 0;  //!< rim height over the camera's height above the ground [1]
};

//! One detected box.
struct DropBoxCandidate {
  //! Bird's-eye pixels, counter-clockwise as displayed; side 0 (corner 0 to 1) is an x side.
  std::array<cv::Point2d, 4> corners_px;
  cv::Point2d centre_px;  //!< intersection of the diagonals [px]
  //! atan2(dv, du) of side 0, in [0, pi) (rectangles) or [0, pi/2) (squares) [rad].
  double yaw_rad = 0;
  double size_x_m = 0;  //!< mean length of sides 0 and 2 [m]
  double size_y_m = 0;  //!< mean length of sides 1 and 3 [m]
  double score = 0;     //!< share of the perimeter supported by oriented edges [1]
};

//! Counters of the last call to find().
struct DropBoxStats {
  int edge_pixels = 0;  //!< Canny pixels inside the valid area
  int segments = 0;     //!< Hough segments kept
  int pairs = 0;        //!< perpendicular, corner-compatible segment pairs
  int hypotheses = 0;   //!< rectangle hypotheses tested (after de-duplication)
  int verified = 0;     //!< rectangles that passed every test
  // Why the others failed (one hypothesis may give several rectangles):
  int rejected_support = 0;    //!< too little edge support on a side or the perimeter
  int rejected_fit = 0;        //!< too few edge points for a side's line fit
  int rejected_angle = 0;      //!< refined corners not square
  int rejected_size = 0;       //!< refined size or aspect ratio off
  int rejected_extension = 0;  //!< too many sides run on past their corners
  int repeated = 0;            //!< rectangles skipped: one started at the same corners
};

//! The detector; holds reusable buffers, so one instance per thread.
class DropBoxFinder {
 public:
  //! Throws std::invalid_argument when a parameter is out of its range.
  explicit DropBoxFinder(DropBoxParams params);

  //! The best box in a bird's-eye image (CV_8UC3 RGB or CV_8UC1) at `px_per_m`, with an
  //! optional CV_8UC1 mask of the same size (0: no source data) and, if known, where the
  //! camera was (without it, walls are taken as seen straight from above). Deterministic.
  //! An empty image gives nullopt; a wrong type, mask, px_per_m or view throws
  //! std::invalid_argument.
  std::optional<DropBoxCandidate> find(const cv::Mat& birds_eye, double px_per_m,
                                       const cv::Mat& valid_mask = {},
                                       const std::optional<DropBoxView>& view = std::nullopt);

  const DropBoxParams& params() const { return params_; }
  //! Counters of the last find().
  const DropBoxStats& stats() const { return stats_; }
  //! Canny edges of the last find() (inside the valid area), for display.
  const cv::Mat& edges() const { return edges_; }
  //! Hough segments of the last find() (x1, y1, x2, y2), for display.
  const std::vector<cv::Vec4i>& segments() const { return segments_; }
  //! Every hypothesis of the last find() that passed all tests (the answer is one of them).
  const std::vector<DropBoxCandidate>& verified() const { return verified_; }

 private:
  DropBoxParams params_;
  DropBoxStats stats_;
  cv::Mat blurred_, dx_, dy_, edges_, valid_, direction_, magnitude_;
  std::vector<cv::Vec4i> segments_;
  std::vector<DropBoxCandidate> verified_;
};

//! Checks `params`; throws std::invalid_argument naming the field.
void validate(const DropBoxParams& params);

//! Reads models/autonomy/drop_box.yaml (its root); errors name file, line and key.
DropBoxParams load_drop_box_params(const firmware_bridge::params::ParameterNode& node);

}  // namespace autonomy::perception
