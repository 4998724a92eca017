#pragma once
// The landing target as the onboard program sees it (paper Sec. 4.1, 5.1):
// frames from each configured camera stream, the attitude and height at each
// frame's exposure from the flight controller's broadcast history, a pattern
// detector per camera on its own thread, and the world-frame target filter.
//
// Two ways to run, chosen by configuration:
//   asynchronous  (the aircraft) frames go to the detectors as they arrive;
//                 the control step fuses whatever detections are finished.
//   synchronous   (lockstep rigs) the control step processes every frame
//                 exposed up to the broadcast closing its period, one frame
//                 per camera at a time, and waits for the detectors: the
//                 outcome then depends only on the frames, not on thread timing,
//                 so a lockstep run repeats exactly.
//
// Height: while the pattern's ring is measured, the visual height correction
// (paper Sec. 5.3) estimates the barometer's offset; the detectors get the
// corrected height, and so does the mission (height_offset_m()).
//
// Frames smaller than the camera's calibration by a common factor (a rig run
// at reduced resolution, a camera gateway that bins pixels) are served by the
// calibration scaled to their size; other sizes are counted and skipped.
#include <Eigen/Geometry>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "autonomy/app/navigation_history.hpp"
#include "autonomy/camera_source/camera_source.hpp"
#include "autonomy/estimation/estimation_params.hpp"
#include "autonomy/estimation/target_filter.hpp"
#include "autonomy/estimation/visual_height.hpp"
#include "autonomy/missions/mission_io.hpp"
#include "autonomy/perception/config.hpp"
#include "autonomy/perception/perception_runner.hpp"
#include "firmware_bridge/field_frame/field_frame.hpp"

namespace autonomy::app {

//! One camera of the configuration: the perception calibration by name, the stream by URI.
struct CameraStreamConfig {
  std::string name;  //!< a camera of models/autonomy/perception.yaml, e.g. "bottom"
  std::string uri;   //!< e.g. stream://unix:/run/rig/mav1/bottom.sock
};

//! Tunables of the tracker (models/autonomy/onboard.yaml, section target_tracker).
struct TargetTrackerParams {
  double body_origin_above_ground_on_feet_m = 0.27;  //!< body origin height when standing [m]
  double visible_timeout_s = 0.2;  //!< a detection this recent makes the pattern visible [s]
  double history_s = 1.0;          //!< broadcast history kept for frame stamps [s]
  double nearest_sample_s = 0.02;  //!< a stamp this far outside the history uses its end [s]
  static TargetTrackerParams load(const std::filesystem::path& onboard_yaml);
};

//! A detection the target filter accepted, in the field frame (for the downlink).
struct FusedDetection {
  double stamp_s = 0;                                   //!< image time, FC clock [s]
  int camera_id = 0;                                    //!< perception camera id
  Eigen::Vector2d p_world_m = Eigen::Vector2d::Zero();  //!< pattern centre [m]
  double confidence = 0;                                //!< overlay agreement [1]
  bool tracking = false;                                //!< found by the window search
};

//! Counters for the log and the downlink.
struct TargetTrackerStats {
  long frames = 0;           //!< frames received
  long frames_bad = 0;       //!< refused: unknown camera, size or format
  long frames_no_state = 0;  //!< refused: no broadcast near the stamp
  long detections = 0;       //!< detections fused or offered to the filter
  long accepted = 0;         //!< detections the filter accepted
  long height_used = 0;      //!< accepted detections the height correction used
};

class TargetTracker {
 public:
  //! Opens every camera source; throws camera_source::CameraSourceError or
  //! std::invalid_argument (a name not in the perception configuration).
  TargetTracker(perception::PerceptionConfig perception, estimation::EstimationParams estimation,
                TargetTrackerParams params, const std::vector<CameraStreamConfig>& cameras,
                firmware_bridge::field_frame::FieldFrame field, bool synchronous);
  ~TargetTracker();

  //! The GNSS correction in effect at a time (subtracted from positions); none: no correction.
  void set_position_correction(std::function<Eigen::Vector2d(double t_s)> offset_field_at) {
    offset_field_at_ = std::move(offset_field_at);
  }
  //! Remembers the attitude and the uncorrected position of a broadcast.
  void add_navigation(const NavigationSample& sample);
  //! Descriptors to wait on for camera data (disconnected sources are left out).
  std::vector<int> wait_fds() const;
  //! Takes every frame the sources have without waiting.
  void read_cameras();
  //! Processes frames up to now, fuses the detections, and predicts the target to `t_s`.
  std::optional<missions::TargetEstimate> step(double t_s);
  //! The detections fused by the last step().
  const std::vector<FusedDetection>& last_detections() const { return fused_; }
  const TargetTrackerStats& stats() const { return stats_; }
  //! Offset to add to the flight controller's (barometric) height [m]; 0 until the ring
  //! has been measured.
  double height_offset_m() const { return height_.valid() ? height_.offset_m() : 0.0; }
  //! True once the height correction has an offset.
  bool height_corrected() const { return height_.valid(); }
  //! One line of counters (tracker, each camera's detector, the filter) for the log.
  std::string summary() const;

 private:
  struct Camera;
  void process_pending(double t_s);
  bool submit(Camera& camera, camera_source::CameraFrame& frame);
  void fuse(const perception::PatternDetection& d);
  void correct_height(const perception::PatternDetection& d, const NavigationSample& nav);

  perception::PerceptionConfig perception_;
  estimation::EstimationParams estimation_;
  TargetTrackerParams params_;
  firmware_bridge::field_frame::FieldFrame field_;
  bool synchronous_;
  std::vector<std::unique_ptr<Camera>> cameras_;
  NavigationHistory history_;
  estimation::TargetFilter filter_;
  estimation::VisualHeightCorrection height_;
  std::function<Eigen::Vector2d(double)> offset_field_at_;
  std::vector<FusedDetection> fused_;
  std::optional<double> last_seen_s_;
  TargetTrackerStats stats_;
};

}  // namespace autonomy::app
