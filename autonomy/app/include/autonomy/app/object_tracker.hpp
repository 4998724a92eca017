#pragma once
// Challenge 3 perception as the onboard program runs it (paper Sec. 4.2-4.3, 6.2):
// frames from the picking camera's stream, the attitude and height at each frame's
// exposure from the broadcast history, and what the mission asked for last:
//   all_colours   every colour on the whole frame (exploration, approach)
//   track_colour  the tracking mode: one colour, a window around the object
//   drop_box      the drop-box detector
//   attached      in addition, the attached-object check for the carried colour
// Detections leave in the field frame (the body's position from the flight
// controller plus the detection's ground-relative offset), as the mission's
// ObjectSightings.
//
// Frames are processed in the control thread. Synchronous (lockstep rigs): every
// frame exposed up to the step's broadcast, in order, so a run repeats exactly.
// Asynchronous (the aircraft): only the newest frame of a step; older ones are
// counted as skipped, never queued behind a slow detector.
#include <Eigen/Geometry>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/app/navigation_history.hpp"
#include "autonomy/camera_source/camera_source.hpp"
#include "autonomy/missions/treasure_hunt_mission.hpp"
#include "autonomy/perception/drop_box_detector.hpp"
#include "autonomy/perception/object_detector.hpp"
#include "firmware_bridge/field_frame/field_frame.hpp"

namespace autonomy::app {

struct ObjectTrackerStats {
  long frames = 0;           //!< received
  long frames_bad = 0;       //!< wrong size or format
  long frames_no_state = 0;  //!< no broadcast near the stamp
  long frames_skipped = 0;   //!< asynchronous: a newer frame came in the same step
  long processed = 0;
  long frames_failed = 0;  //!< a detector threw on the frame (counted, survived)
  long sightings = 0;      //!< objects reported
  long boxes = 0;          //!< drop boxes reported
  long attached_yes = 0, attached_no = 0;
};

//! What the frames since the last step showed.
struct ObjectTrackerStep {
  std::vector<missions::ObjectSighting> objects;
  std::optional<bool> attached;                           //!< newest attached-check answer
  std::optional<std::array<double, 2>> drop_box_world_m;  //!< newest box centre [m]
  //! Its centre relative to the body origin (field axes) [m], and the exposure time [s].
  std::optional<std::array<double, 2>> drop_box_from_body_m;
  double drop_box_stamp_s = 0;
};

class ObjectTracker {
 public:
  //! Opens the stream at `uri`; throws camera_source::CameraSourceError.
  ObjectTracker(perception::CameraModel camera, perception::ObjectPerceptionConfig objects,
                perception::DropBoxConfig drop_box, const std::string& uri,
                firmware_bridge::field_frame::FieldFrame field, NavigationHistory history,
                bool synchronous);
  ~ObjectTracker();

  void add_navigation(const NavigationSample& sample) { history_.add(sample); }
  //! The GNSS correction in effect at a time (subtracted from the broadcast's positions,
  //! as the mission's own position is corrected); none: no correction.
  void set_position_correction(std::function<Eigen::Vector2d(double t_s)> offset_field_at) {
    offset_field_at_ = std::move(offset_field_at);
  }
  //! What the mission wants from the next frames.
  void set_request(const missions::PerceptionRequest& request) { request_ = request; }
  //! Reads the stream and processes frames up to `t_s`; `height_offset_m` turns the
  //! broadcast's barometric height into the body's height above the ground.
  ObjectTrackerStep step(double t_s, double height_offset_m);
  std::vector<int> wait_fds() const;
  //! Takes every frame the stream has without waiting (also done by step()).
  void read_frames();
  const ObjectTrackerStats& stats() const { return stats_; }
  std::string summary() const;

 private:
  struct Detectors;
  void process(const camera_source::CameraFrame& frame, double height_offset_m,
               ObjectTrackerStep& out);
  Detectors& detectors_for(double scale);
  Eigen::Matrix3d R_world_ground() const;

  perception::CameraModel camera_;
  perception::ObjectPerceptionConfig objects_config_;
  perception::DropBoxConfig drop_box_config_;
  std::unique_ptr<camera_source::CameraSource> source_;
  firmware_bridge::field_frame::FieldFrame field_;
  NavigationHistory history_;
  bool synchronous_;
  missions::PerceptionRequest request_;
  std::unique_ptr<Detectors> detectors_;
  std::deque<camera_source::CameraFrame> pending_;
  ObjectTrackerStats stats_;
  std::string last_error_;
  std::function<Eigen::Vector2d(double)> offset_field_at_;
};

}  // namespace autonomy::app
