#include "autonomy/perception/object_detector.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <stdexcept>

#include "autonomy/perception/ground_frame.hpp"

namespace autonomy::perception {

namespace {

// The centre of a disk of `radius_px` whose blob `blob` the view's edge cuts: a
// least-squares fit of a circle of that radius to the blob's outline where it is the
// disk's own edge (pixels of `inner`, away from the view's edge); the centroid of the
// visible part lies towards the view's middle by up to 4r/(3 pi). Gauss-Newton from
// the centroid, which lies on the visible side, so it finds the right one of the two
// circles through a short arc. None when too little outline is left for a fit.
std::optional<cv::Point2d> centre_of_cut_disk(const std::vector<cv::Point>& blob,
                                              const cv::Mat& inner, double radius_px,
                                              const cv::Point2d& centroid) {
  const cv::Rect box = cv::boundingRect(blob) + cv::Size(2, 2) - cv::Point(1, 1);
  cv::Mat mask = cv::Mat::zeros(box.size(), CV_8U);
  for (const cv::Point& q : blob) mask.at<std::uint8_t>(q - box.tl()) = 255;
  std::vector<std::vector<cv::Point>> outlines;
  cv::findContours(mask, outlines, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE, box.tl());
  std::vector<Eigen::Vector2d> edge;
  for (const auto& outline : outlines)
    for (const cv::Point& q : outline)
      if (q.x >= 0 && q.y >= 0 && q.x < inner.cols && q.y < inner.rows && inner.at<std::uint8_t>(q))
        edge.emplace_back(q.x, q.y);
  // A quarter of the circumference at least: a shorter arc fixes the centre poorly.
  if (edge.size() < 8 || static_cast<double>(edge.size()) < 0.5 * radius_px) return std::nullopt;
  Eigen::Vector2d c(centroid.x, centroid.y);
  for (int iteration = 0; iteration < 10; ++iteration) {
    Eigen::Matrix2d JtJ = Eigen::Matrix2d::Zero();
    Eigen::Vector2d Jtr = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& q : edge) {
      const Eigen::Vector2d d = q - c;
      const double n = std::max(d.norm(), 1e-6);
      const Eigen::Vector2d J = -d / n;  // d(|q - c| - r)/dc
      JtJ += J * J.transpose();
      Jtr += J * (n - radius_px);
    }
    if (JtJ.determinant() < 1e-9 * edge.size() * edge.size()) return std::nullopt;
    const Eigen::Vector2d step = -JtJ.ldlt().solve(Jtr);
    c += step;
    if (step.norm() < 0.01) break;
  }
  // The true centre lies within a radius of the visible part's centroid.
  if ((c - Eigen::Vector2d(centroid.x, centroid.y)).norm() > radius_px) return std::nullopt;
  return cv::Point2d(c.x(), c.y());
}

double thread_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

// The bounding box of `mask`'s set pixels, grown by `margin` and clipped, as a list of
// rectangles (one per connected group of a reduced copy of the mask).
// Bounding boxes (with `margin`) of where `likelihood` reaches `seed`, found on a copy
// reduced to cells of `cell_px` pixels.
std::vector<cv::Rect> colour_regions(const cv::Mat& likelihood, std::uint8_t seed, int margin,
                                     int cell_px) {
  // A reduced mask keeps the connected components cheap; a blob is never smaller than
  // a few such cells at the scale the transform chooses.
  cv::Mat small, mask, labels, stats, centroids;
  // At least one cell: a tracking window can be smaller than a cell at a coarse scale.
  const cv::Size cells(std::max(1, likelihood.cols / cell_px),
                       std::max(1, likelihood.rows / cell_px));
  cv::resize(likelihood, small, cells, 0, 0, cv::INTER_AREA);
  cv::threshold(small, mask, seed * 0.5, 255, cv::THRESH_BINARY);
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<cv::Rect> rects;
  const cv::Rect image(0, 0, likelihood.cols, likelihood.rows);
  for (int i = 1; i < n; ++i) {
    cv::Rect r(stats.at<int>(i, cv::CC_STAT_LEFT) * cell_px - margin,
               stats.at<int>(i, cv::CC_STAT_TOP) * cell_px - margin,
               stats.at<int>(i, cv::CC_STAT_WIDTH) * cell_px + 2 * margin,
               stats.at<int>(i, cv::CC_STAT_HEIGHT) * cell_px + 2 * margin);
    r &= image;
    if (!r.empty()) rects.push_back(r);
  }
  return rects;
}

}  // namespace

ObjectDetector::ObjectDetector(const CameraModel& camera, ObjectPerceptionConfig config)
    : camera_(camera), config_(std::move(config)), transform_(camera), table_(config_.colours) {
  const ObjectDetectorParams& p = config_.detector;
  mser_ = cv::MSER::create(p.mser_delta, 10, 400000, p.mser_max_variation);
  // Likelihood images have bright blobs on a dark ground: only that polarity.
  mser_->setPass2Only(true);
}

const ObjectShape& ObjectDetector::shape_of(int colour_index) const {
  return config_.colours.classes[colour_index].kind == ObjectKind::disk ? config_.disk
                                                                        : config_.orange_object;
}

void ObjectDetector::track(int colour_index, const Eigen::Vector3d& p_rel_ground_m) {
  if (colour_index < 0 || colour_index >= table_.classes())
    throw std::invalid_argument("track: no such colour class");
  track_ = Track{colour_index, p_rel_ground_m, 0};
}

void ObjectDetector::stop_tracking() {
  track_.reset();
}

ObjectFrameResult ObjectDetector::detect(const cv::Mat& rgb,
                                         const Eigen::Quaterniond& q_ground_body, double height_m) {
  if (rgb.type() != CV_8UC3 || rgb.cols != camera_.width_px() || rgb.rows != camera_.height_px())
    throw std::invalid_argument("objects: expects an RGB image of the camera's size");
  ObjectFrameResult result;
  const ObjectDetectorParams& p = config_.detector;
  if (!std::isfinite(height_m) || !q_ground_body.coeffs().allFinite() ||
      q_ground_body.norm() < 0.5 || body_tilt_rad(q_ground_body) > p.max_tilt_rad)
    return result;
  const GroundAlignedFrame frame = make_ground_frame(camera_, q_ground_body, height_m, 0.0);
  if (!(frame.height_m > p.min_height_m)) return result;

  std::vector<int> colours;
  cv::Rect2d window;
  const cv::Rect2d* window_ptr = nullptr;
  double r_m = std::min(config_.disk.width_m, config_.orange_object.width_m);
  double top_m = config_.disk.top_height_m;
  if (track_) {
    colours = {track_->colour_index};
    const ObjectShape& shape = shape_of(track_->colour_index);
    r_m = shape.width_m;
    top_m = shape.top_height_m;
  } else {
    for (int c = 0; c < table_.classes(); ++c) colours.push_back(c);
  }
  const double below_m = std::max(frame.height_m - top_m, 0.05);
  result.scale = transform_.scale_for(below_m, r_m, p.target_object_px);
  if (track_) {
    const Eigen::Vector2d xy = frame.from_ground_relative(track_->p_rel_ground_m, below_m);
    if (xy.allFinite()) {
      // The window in normalised plane coordinates: track_window_m on the object plane.
      const double half = p.track_window_m / below_m;
      window = cv::Rect2d(xy.x() / below_m - half, xy.y() / below_m - half, 2 * half, 2 * half);
      window_ptr = &window;
    }
    result.tracking = true;
  }
  const bool test_shape = frame.height_m >= p.shape_free_height_m;
  const double view_px = transform_.view_rect(frame, result.scale, window_ptr).area();
  if (!track_ && view_px > p.coarse_search_above_px)
    search_coarse_to_fine(rgb, frame, result.scale, colours, test_shape, result);
  else
    search_view(rgb, frame, result.scale, window_ptr, colours, nullptr, test_shape, result);
  merge_duplicates(result);
  result.searched = true;

  if (track_) {
    const ObjectDetection* best = nullptr;
    for (const ObjectDetection& d : result.detections)
      if (!best || (d.p_rel_ground_m - track_->p_rel_ground_m).norm() <
                       (best->p_rel_ground_m - track_->p_rel_ground_m).norm())
        best = &d;
    if (best) {
      track_->p_rel_ground_m = best->p_rel_ground_m;
      track_->misses = 0;
    } else if (++track_->misses > p.track_max_misses) {
      track_.reset();
    }
  }
  return result;
}

void ObjectDetector::search_coarse_to_fine(const cv::Mat& rgb, const GroundAlignedFrame& frame,
                                           double s, const std::vector<int>& colours,
                                           bool test_shape, ObjectFrameResult& result) {
  const ObjectDetectorParams& p = config_.detector;
  const double s_coarse = std::max(0.1, std::round(s * p.coarse_scale_ratio * 10.0) / 10.0);
  result.coarse_scale = s_coarse;
  const double t0 = thread_ms();
  transform_.transform(rgb, frame, s_coarse, coarse_view_);
  result.view_size = coarse_view_.image.size();
  const double t1 = thread_ms();
  cv::cvtColor(coarse_view_.image, hsv_, cv::COLOR_RGB2HSV);
  table_.compute(hsv_, coarse_view_.valid, colours, coarse_likelihood_);
  result.transform_ms += t1 - t0;
  result.likelihood_ms += thread_ms() - t1;
  // The mask's cells stay the size they have on the image at s.
  const int cell_px = std::max(1, static_cast<int>(std::lround(4.0 * s_coarse / s)));
  for (std::size_t k = 0; k < colours.size(); ++k) {
    const Surroundings around{&coarse_view_, &coarse_likelihood_[k]};
    const double t2 = thread_ms();
    const std::vector<cv::Rect> rois =
        colour_regions(coarse_likelihood_[k], p.seed_likelihood, p.roi_margin_px, cell_px);
    result.blobs_ms += thread_ms() - t2;
    for (const cv::Rect& r : rois) {
      // The region in normalised plane coordinates (X/h, Y/h), as the tracking window.
      const double f = coarse_view_.focal_px;
      const cv::Rect2d window((r.x + coarse_view_.offset_u_px) / f,
                              (r.y + coarse_view_.offset_v_px) / f, r.width / f, r.height / f);
      search_view(rgb, frame, s, &window, {colours[k]}, &around, test_shape, result);
    }
  }
}

void ObjectDetector::search_view(const cv::Mat& rgb, const GroundAlignedFrame& frame, double s,
                                 const cv::Rect2d* window, const std::vector<int>& colours,
                                 const Surroundings* surroundings, bool test_shape,
                                 ObjectFrameResult& result) {
  const double t0 = thread_ms();
  transform_.transform(rgb, frame, s, view_, window);
  if (!surroundings) result.view_size = view_.image.size();
  const double t1 = thread_ms();
  cv::cvtColor(view_.image, hsv_, cv::COLOR_RGB2HSV);
  table_.compute(hsv_, view_.valid, colours, likelihood_);
  const double t2 = thread_ms();
  // Pixels well inside the view: a blob reaching beyond them is cut by the image's edge
  // (or by the window's, which a window's margin keeps away from whole objects).
  cv::erode(view_.valid, inner_, cv::Mat(), cv::Point(-1, -1), 2, cv::BORDER_CONSTANT,
            cv::Scalar(0));
  for (std::size_t k = 0; k < colours.size(); ++k) {
    const Surroundings own{&view_, &likelihood_[k]};
    search_colour(colours[k], likelihood_[k], surroundings ? *surroundings : own, test_shape,
                  result);
  }
  result.transform_ms += t1 - t0;
  result.likelihood_ms += t2 - t1;
  result.blobs_ms += thread_ms() - t2;
}

void ObjectDetector::search_colour(int colour_index, const cv::Mat& likelihood,
                                   const Surroundings& around, bool test_shape,
                                   ObjectFrameResult& result) {
  const ObjectDetectorParams& p = config_.detector;
  for (const cv::Rect& roi : colour_regions(likelihood, p.seed_likelihood, p.roi_margin_px, 4)) {
    std::vector<std::vector<cv::Point>> regions;
    std::vector<cv::Rect> boxes;
    // Sensor noise makes a dark object's hue, and so its likelihood, grainy; MSER on the
    // raw image then cuts ragged regions with holes. A 3 x 3 Gaussian keeps the outline.
    cv::GaussianBlur(likelihood(roi), smoothed_, cv::Size(3, 3), 0);
    const cv::Mat& part = smoothed_;
    result.roi_pixels += roi.area();
    // Regions larger than the object could be are refused anyway; MSER not listing their
    // pixels saves most of its output work on large coloured markings.
    mser_->setMaxArea(static_cast<int>(std::ceil(shape_of(colour_index).max_area_ratio *
                                                 nominal_area_px(colour_index))) +
                      1);
    mser_->detectRegions(part, regions, boxes);
    result.mser_regions += static_cast<int>(regions.size());
    std::vector<cv::Rect> judged;
    for (std::size_t r = 0; r < regions.size(); ++r) {
      // MSER's nested regions of one blob often differ by a pixel ring: judge one of them.
      const cv::Rect& box = boxes[r];
      const auto same = [&](const cv::Rect& b) {
        return std::abs(b.x - box.x) <= 1 && std::abs(b.y - box.y) <= 1 &&
               std::abs(b.br().x - box.br().x) <= 1 && std::abs(b.br().y - box.br().y) <= 1;
      };
      if (std::any_of(judged.begin(), judged.end(), same)) continue;
      judged.push_back(box);
      std::vector<cv::Point>& blob = regions[r];
      for (cv::Point& q : blob) q += roi.tl();
      std::string why;
      std::optional<ObjectDetection> d = evaluate_blob(colour_index, blob, likelihood, around,
                                                       test_shape, explain_ ? &why : nullptr);
      if (d) {
        result.detections.push_back(std::move(*d));
      } else {
        ++result.rejected;
        if (explain_)
          result.explanations.push_back(config_.colours.classes[colour_index].name + ": " + why);
      }
    }
  }
}

double ObjectDetector::nominal_area_px(int colour_index) const {
  const ObjectShape& shape = shape_of(colour_index);
  const double below_m = std::max(view_.frame.height_m - shape.top_height_m, 0.05);
  const double px_per_m = view_.px_per_m(below_m);
  return (shape.kind == ObjectKind::disk ? std::numbers::pi / 4.0 : 1.0) * shape.length_m *
         shape.width_m * px_per_m * px_per_m;
}

std::optional<ObjectDetection> ObjectDetector::evaluate_blob(
    int colour_index, const std::vector<cv::Point>& blob, const cv::Mat& likelihood,
    const Surroundings& around, bool test_shape, std::string* why) const {
  auto refuse = [&](const char* reason, double value) -> std::optional<ObjectDetection> {
    if (why) {
      char text[160];
      std::snprintf(text, sizeof text, "%zu px at (%d, %d): %s %.3f", blob.size(), blob[0].x,
                    blob[0].y, reason, value);
      *why = text;
    }
    return std::nullopt;
  };
  const ObjectDetectorParams& p = config_.detector;
  const ObjectShape& shape = shape_of(colour_index);
  const double below_m = std::max(view_.frame.height_m - shape.top_height_m, 0.05);
  const double px_per_m = view_.px_per_m(below_m);
  const double nominal_px = nominal_area_px(colour_index);
  const double area_px = static_cast<double>(blob.size());
  if (area_px > shape.max_area_ratio * nominal_px)
    return refuse("area over nominal", area_px / nominal_px);
  if (test_shape && area_px < shape.min_area_ratio * nominal_px)
    return refuse("area over nominal", area_px / nominal_px);
  if (area_px < 4) return refuse("pixels", area_px);

  double sum = 0, sx = 0, sy = 0;
  for (const cv::Point& q : blob) {
    sum += likelihood.at<std::uint8_t>(q);
    sx += q.x;
    sy += q.y;
  }
  // Up high an object cut by the image's edge cannot be judged by its shape: it will be
  // seen whole in another frame. Close to the ground it is taken as it is.
  const bool cut = std::any_of(blob.begin(), blob.end(),
                               [&](const cv::Point& q) { return inner_.at<std::uint8_t>(q) == 0; });
  if (test_shape && cut) return refuse("cut by the image's edge", 0);
  ObjectDetection d;
  d.mean_likelihood = sum / (255.0 * area_px);
  if (d.mean_likelihood < p.min_mean_likelihood)
    return refuse("mean likelihood", d.mean_likelihood);
  cv::Point2d centre(sx / area_px, sy / area_px);
  // A disk partly out of the view (over it, in the last half metre of a pick): its
  // centre from its visible outline, not the visible part's centroid.
  // Mostly out of the view, the outline is too short for a fit: no position is better
  // than one off by up to the radius (the mission holds on the last good one).
  if (cut && shape.kind == ObjectKind::disk) {
    const auto fitted = centre_of_cut_disk(blob, inner_, 0.5 * shape.length_m * px_per_m, centre);
    if (!fitted) return refuse("cut by the image's edge, too little outline", 0);
    centre = *fitted;
  }

  std::vector<cv::Point> hull;
  cv::convexHull(blob, hull);
  // The hull's minimum-area rectangle is the blob's.
  const cv::RotatedRect box = cv::minAreaRect(hull);
  const double long_px = std::max(box.size.width, box.size.height);
  const double short_px = std::max(1.0f, std::min(box.size.width, box.size.height));
  const double hull_area = std::max(1.0, cv::contourArea(hull));
  // A blob of n pixels covers about n + perimeter/2 of hull area: compare like with like.
  d.convexity = std::min(1.0, (area_px) / (hull_area + 0.5 * cv::arcLength(hull, true)));
  if (test_shape) {
    const double aspect = long_px / short_px;
    if (aspect < shape.min_aspect || aspect > shape.max_aspect) return refuse("aspect", aspect);
    if (d.convexity < shape.min_convexity) return refuse("convexity", d.convexity);
  }

  // Contrast: the likelihood inside against a circle around the blob.
  const double radius_px = p.contrast_circle_scale * std::sqrt(area_px / std::numbers::pi) *
                           std::max(1.0, long_px / short_px * 0.5 + 0.5);
  const double outside = circle_likelihood(around, view_.to_plane(centre.x, centre.y, below_m),
                                           radius_px / px_per_m, below_m);
  d.contrast = d.mean_likelihood - std::max(outside, 0.0);
  if (d.contrast < p.min_contrast) return refuse("contrast", d.contrast);

  d.kind = shape.kind;
  d.colour_index = colour_index;
  d.colour = config_.colours.classes[colour_index].name;
  d.length_m = long_px / px_per_m;
  d.width_m = short_px / px_per_m;
  d.area_m2 = area_px / (px_per_m * px_per_m);
  d.score = std::clamp(d.mean_likelihood * d.contrast, 0.0, 1.0);
  d.shape_tested = test_shape;
  locate(d, centre);
  return d;
}

double ObjectDetector::circle_likelihood(const Surroundings& around,
                                         const Eigen::Vector2d& centre_plane_m, double radius_m,
                                         double plane_height_m) const {
  const int n = config_.detector.contrast_circle_samples;
  const cv::Mat& likelihood = *around.likelihood;
  double sum = 0;
  int samples = 0;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const Eigen::Vector2d on_plane =
        centre_plane_m + radius_m * Eigen::Vector2d(std::cos(a), std::sin(a));
    const Eigen::Vector2d uv = around.view->to_pixel(on_plane, plane_height_m);
    const cv::Point q(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
    if (q.x < 0 || q.y < 0 || q.x >= likelihood.cols || q.y >= likelihood.rows) continue;
    if (!around.view->valid.at<std::uint8_t>(q)) continue;
    sum += likelihood.at<std::uint8_t>(q);
    ++samples;
  }
  return samples > 0 ? sum / (255.0 * samples) : -1.0;
}

void ObjectDetector::locate(ObjectDetection& d, const cv::Point2d& c) const {
  const ObjectShape& shape = shape_of(d.colour_index);
  const double below_m = std::max(view_.frame.height_m - shape.top_height_m, 0.05);
  d.p_plane_m = view_.to_plane(c.x, c.y, below_m);
  d.p_rel_ground_m = view_.frame.to_ground_relative(d.p_plane_m.x(), d.p_plane_m.y(), below_m);
  std::vector<cv::Point2d> px;
  const Eigen::Vector3d v =
      view_.frame.R_camera_aligned * Eigen::Vector3d(d.p_plane_m.x(), d.p_plane_m.y(), below_m);
  project_points(camera_, {cv::Point3d(v.x(), v.y(), v.z())}, px);
  d.center_px = px.front();
}

void ObjectDetector::merge_duplicates(ObjectFrameResult& result) const {
  // MSER nests regions: keep the best-scoring blob among those of one colour at one place.
  std::vector<ObjectDetection>& all = result.detections;
  std::sort(all.begin(), all.end(),
            [](const ObjectDetection& a, const ObjectDetection& b) { return a.score > b.score; });
  std::vector<ObjectDetection> kept;
  for (ObjectDetection& d : all) {
    const ObjectShape& shape = shape_of(d.colour_index);
    const double near_m = config_.detector.duplicate_distance_ratio * shape.width_m;
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const ObjectDetection& k) {
      return k.colour_index == d.colour_index && (k.p_plane_m - d.p_plane_m).norm() < near_m;
    });
    if (!duplicate) kept.push_back(std::move(d));
  }
  all = std::move(kept);
}

AttachedCheck ObjectDetector::attached(const cv::Mat& rgb, int colour_index) {
  if (rgb.type() != CV_8UC3 || rgb.empty())
    throw std::invalid_argument("attached: expects an RGB image");
  if (colour_index < 0 || colour_index >= table_.classes())
    throw std::invalid_argument("attached: no such colour class");
  const ObjectDetectorParams& p = config_.detector;
  cv::resize(rgb, small_, cv::Size(), p.attached_scale, p.attached_scale, cv::INTER_AREA);
  cv::cvtColor(small_, small_hsv_, cv::COLOR_RGB2HSV);
  std::vector<cv::Mat> lik;
  table_.compute(small_hsv_, {colour_index}, lik);
  cv::Mat mask, labels, stats, centroids;
  cv::threshold(lik.front(), mask, p.attached_likelihood - 1, 255, cv::THRESH_BINARY);
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  // Where the held disk's centre appears in the reduced image, and the allowed offset.
  const Eigen::Vector3d disk_camera =
      camera_.R_body_camera.transpose() * (p.attached_disk_body_m - camera_.p_body_camera_m);
  std::vector<cv::Point2d> uv;
  project_points(camera_, {cv::Point3d(disk_camera.x(), disk_camera.y(), disk_camera.z())}, uv);
  const double s = static_cast<double>(small_.cols) / rgb.cols;
  const cv::Point2d expected(uv[0].x * s, uv[0].y * s);
  const double max_offset_px =
      p.attached_max_offset_m * camera_.K()(0, 0) / std::max(disk_camera.z(), 0.05) * s;
  int largest = 0;
  for (int i = 1; i < n; ++i) {
    const cv::Point2d c(centroids.at<double>(i, 0), centroids.at<double>(i, 1));
    if (std::hypot(c.x - expected.x, c.y - expected.y) > max_offset_px) continue;
    largest = std::max(largest, stats.at<int>(i, cv::CC_STAT_AREA));
  }
  AttachedCheck check;
  check.area_fraction = static_cast<double>(largest) / (small_.cols * small_.rows);
  check.attached = check.area_fraction >= p.attached_min_area_fraction;
  return check;
}

}  // namespace autonomy::perception
