#include "autonomy/app/object_tracker.hpp"

#include <cmath>
#include <cstdio>

namespace autonomy::app {

using namespace std::chrono_literals;

//! The detectors at one image scale (built again when the stream's size changes).
struct ObjectTracker::Detectors {
  double scale;
  perception::ObjectDetector objects;
  perception::DropBoxDetector drop_box;
  Detectors(double s, const perception::CameraModel& camera,
            const perception::ObjectPerceptionConfig& o, const perception::DropBoxConfig& b)
      : scale(s), objects(camera, o), drop_box(camera, b) {}
};

ObjectTracker::ObjectTracker(perception::CameraModel camera,
                             perception::ObjectPerceptionConfig objects,
                             perception::DropBoxConfig drop_box, const std::string& uri,
                             firmware_bridge::field_frame::FieldFrame field,
                             NavigationHistory history, bool synchronous)
    : camera_(std::move(camera)),
      objects_config_(std::move(objects)),
      drop_box_config_(std::move(drop_box)),
      source_(camera_source::open_camera_source(uri)),
      field_(std::move(field)),
      history_(std::move(history)),
      synchronous_(synchronous) {}

ObjectTracker::~ObjectTracker() = default;

std::vector<int> ObjectTracker::wait_fds() const {
  const int fd = source_->wait_fd();
  return fd >= 0 ? std::vector<int>{fd} : std::vector<int>{};
}

Eigen::Matrix3d ObjectTracker::R_world_ground() const {
  Eigen::Matrix3d R;  // ground = NED, world = the field frame
  for (int i = 0; i < 3; ++i) R.col(i) = field_.field_from_ned(Eigen::Vector3d::Unit(i));
  return R;
}

ObjectTracker::Detectors& ObjectTracker::detectors_for(double scale) {
  if (!detectors_ || detectors_->scale != scale)
    detectors_ = std::make_unique<Detectors>(scale, camera_.scaled(scale), objects_config_,
                                             drop_box_config_);
  return *detectors_;
}

void ObjectTracker::read_frames() {
  camera_source::CameraFrame f;
  while (source_->next(f, 0ms)) {
    ++stats_.frames;
    pending_.push_back(std::move(f));
    f = {};
  }
}

ObjectTrackerStep ObjectTracker::step(double t_s, double height_offset_m) {
  read_frames();
  ObjectTrackerStep out;
  if (!synchronous_ && pending_.size() > 1) {
    stats_.frames_skipped += static_cast<long>(pending_.size()) - 1;
    pending_.erase(pending_.begin(), std::prev(pending_.end()));
  }
  while (!pending_.empty() && (!synchronous_ || pending_.front().timestamp_us * 1e-6 <= t_s)) {
    process(pending_.front(), height_offset_m, out);
    pending_.pop_front();
  }
  return out;
}

void ObjectTracker::process(const camera_source::CameraFrame& frame, double height_offset_m,
                            ObjectTrackerStep& out) {
  const double scale = static_cast<double>(frame.width) / camera_.width_px();
  if (frame.format != camera_source::PixelFormat::rgb8 || frame.width <= 0 ||
      std::lround(camera_.height_px() * scale) != frame.height || frame.stride < 3 * frame.width ||
      frame.data.size() < static_cast<std::size_t>(frame.stride) * frame.height) {
    ++stats_.frames_bad;
    return;
  }
  const double stamp_s = frame.timestamp_us * 1e-6;
  const auto nav = history_.at(stamp_s);
  if (!nav) {
    ++stats_.frames_no_state;
    return;
  }
  ++stats_.processed;
  const cv::Mat rgb(frame.height, frame.width, CV_8UC3,
                    const_cast<std::uint8_t*>(frame.data.data()),
                    static_cast<std::size_t>(frame.stride));
  const double height_m = nav->p_world_m.z() + height_offset_m;
  const Eigen::Matrix3d R = R_world_ground();
  Eigen::Vector3d p_body = nav->p_world_m;
  if (offset_field_at_) p_body.head<2>() -= offset_field_at_(stamp_s);
  const auto to_world = [&](const Eigen::Vector3d& p_rel_ground_m) {
    const Eigen::Vector3d p = p_body + R * p_rel_ground_m;
    return std::array<double, 2>{p.x(), p.y()};
  };
  try {
    Detectors& d = detectors_for(scale);
    using Mode = missions::PerceptionRequest::Mode;
    const int colour = objects_config_.colours.index_of(request_.colour);
    if (request_.mode == Mode::all_colours || request_.mode == Mode::track_colour) {
      if (request_.mode == Mode::track_colour && colour >= 0) {
        const Eigen::Vector3d p_obj(request_.p_world_m[0], request_.p_world_m[1],
                                    p_body.z() - height_m);
        d.objects.track(colour, R.transpose() * (p_obj - p_body));
      } else {
        d.objects.stop_tracking();
      }
      for (const auto& o : d.objects.detect(rgb, nav->q_ned_frd, height_m).detections) {
        const Eigen::Vector3d from_body = R * o.p_rel_ground_m;
        out.objects.push_back({stamp_s, o.colour, o.kind == perception::ObjectKind::disk,
                               to_world(o.p_rel_ground_m), o.score,
                               std::array<double, 2>{from_body.x(), from_body.y()}});
        ++stats_.sightings;
      }
    } else if (request_.mode == Mode::drop_box) {
      if (const auto box = d.drop_box.detect(rgb, nav->q_ned_frd, height_m)) {
        out.drop_box_world_m = to_world(box->p_rel_ground_m);
        const Eigen::Vector3d from_body = R * box->p_rel_ground_m;
        out.drop_box_from_body_m = std::array<double, 2>{from_body.x(), from_body.y()};
        out.drop_box_stamp_s = stamp_s;
        ++stats_.boxes;
      }
    }
    if (request_.attached_check && colour >= 0) {
      out.attached = d.objects.attached(rgb, colour).attached;
      ++(*out.attached ? stats_.attached_yes : stats_.attached_no);
    }
  } catch (const std::exception& e) {
    // A detector refusing a frame (an OpenCV assertion on an odd window) costs the frame,
    // never the flight: counted, the next frame goes on.
    ++stats_.frames_failed;
    last_error_ = e.what();
  }
}

std::string ObjectTracker::summary() const {
  char line[256];
  std::snprintf(line, sizeof line,
                "objects: frames %ld (bad %ld, no state %ld, skipped %ld), processed %ld, "
                "sightings %ld, boxes %ld, attached %ld/%ld, failed %ld",
                stats_.frames, stats_.frames_bad, stats_.frames_no_state, stats_.frames_skipped,
                stats_.processed, stats_.sightings, stats_.boxes, stats_.attached_yes,
                stats_.attached_yes + stats_.attached_no, stats_.frames_failed);
  return stats_.frames_failed ? line + std::string(" (last: ") + last_error_ + ")" : line;
}

}  // namespace autonomy::app
