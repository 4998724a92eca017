# Challenge 3 drop-box detector (paper Sec. "Drop Box Detection"; docs/perception-drop-box.md).
# Read by autonomy_perception (load_drop_box_params). Works on the metric bird's-eye
# image: pixel quantities are at the density target_box_px implies. Each parameter
# carries value, unit, min, max, description (linted by tests/params).

box:
  size_x_m: {value: 1.0, unit: m, min: 0.05, max: 20.0, description: "box side reported first (sets the yaw) (assumed; rules: open box about 1 m x 1 m)"}
  size_y_m: {value: 1.0, unit: m, min: 0.05, max: 20.0, description: the other box side (assumed)}
  target_box_px: {value: 48, unit: px, min: 8, max: 1000, description: "bird's-eye density the caller should provide: the shorter box side in pixels (scale s = target_box_px h / (r f))"}
  size_tolerance: {value: 0.2, unit: "1", min: 0.01, max: 0.9, description: "allowed relative error of each measured side (wall height parallax, height error)"}
  aspect_tolerance: {value: 0.1, unit: "1", min: 0.01, max: 0.9, description: "allowed relative error of the long/short side ratio; sizes closer than this to 1 count as a square"}
  perpendicular_tolerance_deg: {value: 8.0, unit: deg, min: 0.5, max: 45, description: "Hough segment pairs (and the refit sides) are perpendicular to within this"}
  corner_angle_tolerance_deg: {value: 4.0, unit: deg, min: 0.1, max: 45, description: "corners of the refined rectangle (least-squares sides): 90 deg plus/minus this (bird's-eye attitude error included)"}
  min_box_px: {value: 12, unit: px, min: 4, max: 1000, description: shorter box side in the image below which nothing is searched}

edges:
  blur_sigma_px: {value: 1.0, unit: px, min: 0.0, max: 10, description: "Gaussian smoothing before the gradient (sand texture, glints); 0: none"}
  canny_low: {value: 40, unit: "1", min: 1, max: 5000, description: "Canny hysteresis low threshold on the L2 3x3 Sobel magnitude of the strongest colour channel (8-bit)"}
  canny_high: {value: 90, unit: "1", min: 1, max: 5000, description: Canny hysteresis high threshold (same units)}
  mask_border_px: {value: 3.0, unit: px, min: 0.0, max: 50, description: "edges this close to invalid pixels (no source data) are ignored"}
  orientation_tolerance_deg: {value: 20.0, unit: deg, min: 1, max: 89, description: "an edge pixel supports a side if its gradient is this close to the side's normal (either polarity)"}

segments:
  hough_threshold_share: {value: 0.25, unit: "1", min: 0.01, max: 1.0, description: "HoughLinesP accumulator threshold, as a share of the shorter box side in pixels"}
  min_segment_share: {value: 0.3, unit: "1", min: 0.01, max: 1.0, description: "shortest Hough segment, as a share of the shorter box side"}
  max_line_gap_px: {value: 3.0, unit: px, min: 0.0, max: 100, description: gap along a segment that HoughLinesP bridges}
  max_segments: {value: 300, unit: "1", min: 2, max: 100000, description: longest segments kept per image}
  orientation_bin_deg: {value: 5.0, unit: deg, min: 0.5, max: 45, description: "bin width of the hash table keyed on segment orientation mod 180 deg"}
  max_corner_gap_share: {value: 0.5, unit: "1", min: 0.0, max: 2.0, description: "largest distance from a segment's near end to the pair's corner, as a share of the longer box side"}
  max_corner_overshoot_share: {value: 0.1, unit: "1", min: 0.0, max: 1.0, description: "largest run of a segment past the pair's corner, as a share of the shorter box side (at least 2 px)"}

ransac:
  max_pairs: {value: 1500, unit: "1", min: 1, max: 10000000, description: "perpendicular segment pairs tested per image; all of them if fewer, else a seeded random sample"}
  seed: {value: 1, unit: "1", min: 0, max: 2147483647, description: "seed of the pair sampling, reset on every image (same image, same answer)"}

verification:
  corner_margin_px: {value: 2.0, unit: px, min: 0.0, max: 50, description: side ends skipped when counting edge support (Canny breaks at corners)}
  near_side_band_px: {value: 3.0, unit: px, min: 1, max: 20, description: "search band around the line of a seed segment"}
  far_side_extra_band_px: {value: 3.0, unit: px, min: 0.0, max: 20, description: "the far sides are searched over size_tolerance times the side plus this"}
  verify_band_px: {value: 1.5, unit: px, min: 0.0, max: 10, description: support band around a refined side}
  max_refit_shift_px: {value: 1.5, unit: px, min: 0.1, max: 20, description: "a side's least-squares refit may move this far at either end; more (it followed a shadow edge beside the rim) and the nearer edge is fitted instead"}
  min_side_support: {value: 0.6, unit: "1", min: 0.01, max: 1.0, description: "share of each side's valid samples that need an edge"}
  min_score: {value: 0.75, unit: "1", min: 0.01, max: 1.0, description: "share of the whole valid perimeter that needs an edge (the reported score)"}
  min_visible_share: {value: 0.6, unit: "1", min: 0.01, max: 1.0, description: "share of each side that must lie on valid pixels"}
  extension_start_share: {value: 0.1, unit: "1", min: 0.0, max: 2.0, description: "the continuation test past each corner starts this far out, as a share of the side"}
  extension_end_share: {value: 0.4, unit: "1", min: 0.0, max: 2.0, description: "and ends this far out"}
  max_extension_support: {value: 0.5, unit: "1", min: 0.0, max: 1.0, description: "a side end whose continuation has more edge support than this continues (a painted line, not a box rim)"}
  max_extended_ends: {value: 4, unit: "1", min: 0, max: 8, description: "of the 8 side ends, at most this many may continue (a grid of painted lines has all 8)"}

selection:
  nested_score_margin: {value: 0.1, unit: "1", min: 0.0, max: 1.0, description: "candidates overlapping the best one with a score at most this much lower compete; the largest one that does not merely add a shadow or a strip of ground to a smaller one wins (the outline is the outermost rectangle: floor and inner walls lie inside)"}
  shadow_probe_px: {value: 2.5, unit: px, min: 0.5, max: 20, description: "the ground outside a side is sampled this far from it"}
  shadow_min_ratio: {value: 0.3, unit: "1", min: 0.0, max: 1.0, description: "a band that an enclosing candidate adds is a shadow if its colour over the ground's outside is at least this in every channel"}
  shadow_max_ratio: {value: 0.85, unit: "1", min: 0.0, max: 1.0, description: "and at most this"}
  shadow_max_spread: {value: 0.15, unit: "1", min: 0.0, max: 1.0, description: "and the channels' ratios differ by at most this (the same hue; assumed: real shadows are slightly bluer)"}
  strip_max_difference: {value: 25, unit: "1", min: 0, max: 255, description: "a band whose median colour (8-bit, every channel) beyond the side's corners is within this of its colour along the side is a strip on the ground (a painted line along the box), not a wall"}
  wall_face_tolerance_px: {value: 1.5, unit: px, min: 0.1, max: 20, description: "a band that an enclosing candidate adds beside a side facing the camera's nadir is that wall's outer face (its foot on the ground appears nearer the nadir; the rim is the inner edge) if its width is the parallax rim_height / camera height x the rim's distance from the nadir to within this"}
  face_edge_margin_px: {value: 1.0, unit: px, min: 0.0, max: 10, description: "rim or foot, when the edges do not tell (a faint rim): the colour bands on either side of a side start and end this far from the edges (their blur)"}
  face_probe_px: {value: 3.0, unit: px, min: 1, max: 20, description: "width of the strip beyond each band that the band is compared with"}
  face_min_contrast: {value: 6, unit: "1", min: 0, max: 255, description: "a band is the wall's face if its median colour differs from the strip beyond by at least this (8-bit, largest channel)"}
  face_contrast_ratio: {value: 2.0, unit: "1", min: 1, max: 100, description: "and by this many times the other band's contrast (that one is floor or ground, like what lies beyond it)"}
  face_evidence_share: {value: 0.03, unit: "1", min: 0.0, max: 1.0, description: "rim or foot of two opposite sides: the choice whose distance is nearest the box's size wins, a choice against the edges' or the colours' evidence costing this much relative size error (a faint rim, a shadow's edge where the rim would be)"}

# How the caller (DropBoxDetector) makes the bird's-eye image for the finder.
view:
  rim_height_m: {value: 0.3, unit: m, min: 0.0, max: 5.0, description: "height of the box's rim above the ground: the plane the bird's-eye image shows (models/render/treasure_hunt_scene.yaml wall height)"}
  max_tilt_deg: {value: 35, unit: deg, min: 0, max: 89, description: frames taken with the body tilted more than this are not searched}
