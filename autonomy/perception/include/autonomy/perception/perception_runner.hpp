#pragma once
// Both cameras, each on its own thread: a frame goes to its camera's worker
// through a one-frame mailbox (a newer frame replaces one not yet started, and
// the drop is counted: latency matters more than completeness), and detections
// come back, in completion order, through a queue the caller drains.

#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "autonomy/perception/config.hpp"
#include "autonomy/perception/pattern_detector.hpp"

namespace autonomy::perception {

//! One camera image with what the detector needs to interpret it.
struct CameraFrame {
  cv::Mat image;       //!< CV_8UC1; the caller must not write it after submitting
  double stamp_s = 0;  //!< capture time [s]
  int camera_id = 0;   //!< which camera
  Eigen::Quaterniond q_ground_body = Eigen::Quaterniond::Identity();  //!< attitude at capture
  double height_m = 0;  //!< body height above the ground at capture [m]
};

//! Counters of one worker.
struct WorkerStats {
  long submitted = 0;      //!< frames handed in
  long dropped = 0;        //!< frames replaced before they were processed
  long processed = 0;      //!< frames processed
  DetectorStats detector;  //!< the detector's own counters
};

//! Runs one PatternDetector per configured camera on its own thread.
class PerceptionRunner {
 public:
  explicit PerceptionRunner(const PerceptionConfig& config);
  ~PerceptionRunner();
  PerceptionRunner(const PerceptionRunner&) = delete;
  PerceptionRunner& operator=(const PerceptionRunner&) = delete;

  //! Hands a frame to its camera; false (and counted) for an unknown camera id.
  bool submit(CameraFrame frame);
  //! Detections finished since the last call.
  std::vector<PatternDetection> take_detections();
  //! Blocks until every worker has processed its mailbox.
  void wait_idle();
  //! Counters of the worker of `camera_id` (zeros for an unknown id).
  WorkerStats stats(int camera_id) const;
  //! Frames refused for an unknown camera id.
  long unknown_camera_frames() const;

 private:
  struct Worker;
  void run(Worker& w);

  std::vector<std::unique_ptr<Worker>> workers_;
  mutable std::mutex out_mutex_;
  std::vector<PatternDetection> out_;
  long unknown_camera_ = 0;
};

}  // namespace autonomy::perception
