#include "autonomy/app/target_tracker.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::app {

using firmware_bridge::params::ParameterNode;
using namespace std::chrono_literals;

namespace {

// The frame as an 8-bit grey image the detector owns.
std::optional<cv::Mat> grey_image(const camera_source::CameraFrame& f) {
  if (f.width <= 0 || f.height <= 0) return std::nullopt;
  if (f.format == camera_source::PixelFormat::mono8) {
    if (f.stride < f.width || f.data.size() < static_cast<std::size_t>(f.stride) * f.height)
      return std::nullopt;
    cv::Mat view(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.data.data()),
                 static_cast<std::size_t>(f.stride));
    return view.clone();
  }
  if (f.format == camera_source::PixelFormat::rgb8) {
    if (f.stride < 3 * f.width || f.data.size() < static_cast<std::size_t>(f.stride) * f.height)
      return std::nullopt;
    cv::Mat view(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.data.data()),
                 static_cast<std::size_t>(f.stride));
    cv::Mat grey;
    cv::cvtColor(view, grey, cv::COLOR_RGB2GRAY);
    return grey;
  }
  return std::nullopt;
}

}  // namespace

TargetTrackerParams TargetTrackerParams::load(const std::filesystem::path& onboard_yaml) {
  const auto node = ParameterNode::load_file(onboard_yaml).child("target_tracker");
  TargetTrackerParams p;
  p.body_origin_above_ground_on_feet_m = node.number("body_origin_above_ground_on_feet_m", 0, 2);
  p.visible_timeout_s = node.number("visible_timeout_s", 0.001, 10);
  p.history_s = node.number("history_s", 0.05, 10);
  p.nearest_sample_s = node.number("nearest_sample_s", 0.0, 1.0);
  return p;
}

struct TargetTracker::Camera {
  std::string name;
  perception::CameraModel model;  // as calibrated, full resolution
  std::unique_ptr<camera_source::CameraSource> source;
  double scale = 0;  // of the runner's model; 0 before the first frame
  std::unique_ptr<perception::PerceptionRunner> runner;
  std::deque<camera_source::CameraFrame> pending;
};

TargetTracker::TargetTracker(perception::PerceptionConfig perception,
                             estimation::EstimationParams estimation, TargetTrackerParams params,
                             const std::vector<CameraStreamConfig>& cameras,
                             firmware_bridge::field_frame::FieldFrame field, bool synchronous)
    : perception_(std::move(perception)),
      estimation_(estimation),
      params_(params),
      field_(std::move(field)),
      synchronous_(synchronous),
      history_(params_.history_s, params_.nearest_sample_s),
      filter_(estimation_.target),
      height_(estimation_.height, perception_.pattern.height_above_ground_m) {
  for (const auto& c : cameras) {
    const auto it =
        std::find_if(perception_.cameras.begin(), perception_.cameras.end(),
                     [&](const perception::CameraModel& m) { return m.name == c.name; });
    if (it == perception_.cameras.end()) {
      throw std::invalid_argument("cameras: '" + c.name +
                                  "' is not a camera of models/autonomy/perception.yaml");
    }
    auto cam = std::make_unique<Camera>();
    cam->name = c.name;
    cam->model = *it;
    cam->source = camera_source::open_camera_source(c.uri);
    cameras_.push_back(std::move(cam));
  }
}

TargetTracker::~TargetTracker() = default;

void TargetTracker::add_navigation(const NavigationSample& sample) {
  history_.add(sample);
}

std::vector<int> TargetTracker::wait_fds() const {
  std::vector<int> fds;
  for (const auto& c : cameras_) {
    if (const int fd = c->source->wait_fd(); fd >= 0) fds.push_back(fd);
  }
  return fds;
}

void TargetTracker::read_cameras() {
  for (auto& c : cameras_) {
    camera_source::CameraFrame f;
    while (c->source->next(f, 0ms)) {
      ++stats_.frames;
      c->pending.push_back(std::move(f));
      f = {};
    }
  }
}

bool TargetTracker::submit(Camera& camera, camera_source::CameraFrame& frame) {
  const auto image = grey_image(frame);
  const double scale = static_cast<double>(frame.width) / camera.model.width_px();
  if (!image || std::lround(camera.model.height_px() * scale) != frame.height) {
    ++stats_.frames_bad;
    return false;
  }
  const double stamp_s = frame.timestamp_us * 1e-6;
  const auto nav = history_.at(stamp_s);
  if (!nav) {
    ++stats_.frames_no_state;
    return false;
  }
  if (!camera.runner || scale != camera.scale) {
    perception::PerceptionConfig one = perception_;
    one.cameras = {camera.model.scaled(scale)};
    camera.runner.reset();  // joins its thread before the new one starts
    camera.runner = std::make_unique<perception::PerceptionRunner>(one);
    camera.scale = scale;
  }
  perception::CameraFrame in;
  in.image = *image;
  in.stamp_s = stamp_s;
  in.camera_id = camera.model.id;
  in.q_ground_body = nav->q_ned_frd;
  in.height_m = nav->p_world_m.z() + params_.body_origin_above_ground_on_feet_m + height_offset_m();
  return camera.runner->submit(std::move(in));
}

void TargetTracker::process_pending(double t_s) {
  std::vector<perception::PatternDetection> finished;
  auto collect = [&] {
    for (auto& c : cameras_) {
      if (!c->runner) continue;
      auto d = c->runner->take_detections();
      finished.insert(finished.end(), d.begin(), d.end());
    }
  };
  if (synchronous_) {
    // One frame per camera at a time, then wait: no mailbox ever replaces a
    // frame. Only frames exposed up to the step's broadcast count, and only the
    // broadcasts up to it are used for them, however far the reading got.
    for (;;) {
      bool any = false;
      for (auto& c : cameras_) {
        if (c->pending.empty() || c->pending.front().timestamp_us * 1e-6 > t_s) continue;
        submit(*c, c->pending.front());
        c->pending.pop_front();
        any = true;
      }
      if (!any) break;
      for (auto& c : cameras_) {
        if (c->runner) c->runner->wait_idle();
      }
      collect();
    }
  } else {
    for (auto& c : cameras_) {
      for (auto& f : c->pending) submit(*c, f);
      c->pending.clear();
    }
    collect();
  }
  std::sort(finished.begin(), finished.end(), [](const auto& a, const auto& b) {
    return a.stamp_s != b.stamp_s ? a.stamp_s < b.stamp_s : a.camera_id < b.camera_id;
  });
  for (const auto& d : finished) fuse(d);
}

void TargetTracker::fuse(const perception::PatternDetection& d) {
  ++stats_.detections;
  const auto nav = history_.at(d.stamp_s);
  if (!nav) return;
  Eigen::Matrix3d R_world_ground;  // ground = NED, world = the field frame
  for (int i = 0; i < 3; ++i)
    R_world_ground.col(i) = field_.field_from_ned(Eigen::Vector3d::Unit(i));
  Eigen::Vector3d p_world_body =
      nav->p_world_m + Eigen::Vector3d(0, 0, params_.body_origin_above_ground_on_feet_m);
  if (offset_field_at_) p_world_body.head<2>() -= offset_field_at_(d.stamp_s);
  const auto obs = estimation::observation_from_relative(
      d.stamp_s, d.camera_id, d.p_rel_ground_m, p_world_body, R_world_ground,
      d.horizontal_distance_m, estimation_.target);
  const auto r = filter_.update(obs);
  if (r == estimation::UpdateResult::kAccepted || r == estimation::UpdateResult::kInitialised) {
    ++stats_.accepted;
    last_seen_s_ = std::max(last_seen_s_.value_or(d.stamp_s), d.stamp_s);
    fused_.push_back({d.stamp_s, d.camera_id, obs.p_world_m, d.confidence, d.tracking});
    correct_height(d, *nav);
  }
}

void TargetTracker::correct_height(const perception::PatternDetection& d,
                                   const NavigationSample& nav) {
  // Only detections the target filter accepted: a spurious one off the pattern's track
  // must not move the height either.
  estimation::VisualHeightMeasurement m;
  m.stamp_s = d.stamp_s;
  m.body_height_above_pattern_m = d.p_rel_ground_m.z();  // NED: the pattern is below
  m.baro_height_m = nav.p_world_m.z() + params_.body_origin_above_ground_on_feet_m;
  m.ring_measured = d.ring_measured;
  m.confidence = d.confidence;
  if (height_.update(m) == estimation::HeightUpdate::kAccepted) ++stats_.height_used;
}

std::string TargetTracker::summary() const {
  std::string line =
      "frames " + std::to_string(stats_.frames) + " (bad " + std::to_string(stats_.frames_bad) +
      ", no state " + std::to_string(stats_.frames_no_state) + "), detections " +
      std::to_string(stats_.detections) + ", fused " + std::to_string(stats_.accepted);
  for (const auto& c : cameras_) {
    if (!c->runner) continue;
    const auto w = c->runner->stats(c->model.id);
    line += "; " + c->name + ": processed " + std::to_string(w.processed) + ", dropped " +
            std::to_string(w.dropped) + ", detections " + std::to_string(w.detector.detections) +
            ", tracking " + std::to_string(w.detector.tracking_frames) + ", no region " +
            std::to_string(w.detector.no_region) + ", too low " +
            std::to_string(w.detector.too_low);
  }
  const auto& f = filter_.stats();
  line += "; filter: accepted " + std::to_string(f.accepted) + ", outliers " +
          std::to_string(f.outliers) + ", stale " + std::to_string(f.stale) + ", starts " +
          std::to_string(f.initialisations);
  char height[96];
  std::snprintf(height, sizeof height, "; height: used %ld, outliers %ld, offset %+.2f m",
                stats_.height_used, height_.outliers(), height_offset_m());
  line += height;
  return line;
}

std::optional<missions::TargetEstimate> TargetTracker::step(double t_s) {
  fused_.clear();
  read_cameras();
  process_pending(t_s);
  if (!last_seen_s_) return std::nullopt;
  const auto e = filter_.step(t_s);
  missions::TargetEstimate t;
  t.p_world_m = {e.p_world_m.x(), e.p_world_m.y()};
  t.v_world_m_s = {e.v_world_m_s.x(), e.v_world_m_s.y()};
  t.pattern_height_m = perception_.pattern.height_above_ground_m;
  t.visible = e.valid && t_s - *last_seen_s_ <= params_.visible_timeout_s;
  t.last_seen_s = *last_seen_s_;
  return t;
}

}  // namespace autonomy::app
