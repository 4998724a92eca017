#include "autonomy/perception/perception_runner.hpp"

#include <optional>

namespace autonomy::perception {

struct PerceptionRunner::Worker {
  explicit Worker(PatternDetector d) : detector(std::move(d)) {}
  PatternDetector detector;
  std::mutex mutex;
  std::condition_variable cv;
  std::optional<CameraFrame> mailbox;
  bool busy = false;
  bool stop = false;
  WorkerStats stats;
  std::thread thread;
};

PerceptionRunner::PerceptionRunner(const PerceptionConfig& config) {
  for (const CameraModel& cam : config.cameras) {
    workers_.push_back(
        std::make_unique<Worker>(PatternDetector(cam, config.pattern, config.detector)));
  }
  for (auto& w : workers_) w->thread = std::thread([this, p = w.get()] { run(*p); });
}

PerceptionRunner::~PerceptionRunner() {
  for (auto& w : workers_) {
    {
      std::lock_guard<std::mutex> lock(w->mutex);
      w->stop = true;
    }
    w->cv.notify_all();
  }
  for (auto& w : workers_) w->thread.join();
}

bool PerceptionRunner::submit(CameraFrame frame) {
  for (auto& w : workers_) {
    if (w->detector.camera().id != frame.camera_id) continue;
    {
      std::lock_guard<std::mutex> lock(w->mutex);
      ++w->stats.submitted;
      if (w->mailbox) ++w->stats.dropped;
      w->mailbox = std::move(frame);
    }
    w->cv.notify_all();
    return true;
  }
  std::lock_guard<std::mutex> lock(out_mutex_);
  ++unknown_camera_;
  return false;
}

void PerceptionRunner::run(Worker& w) {
  std::unique_lock<std::mutex> lock(w.mutex);
  for (;;) {
    w.cv.wait(lock, [&] { return w.stop || w.mailbox.has_value(); });
    if (w.stop) return;
    CameraFrame frame = std::move(*w.mailbox);
    w.mailbox.reset();
    w.busy = true;
    lock.unlock();
    // Only this thread touches the detector, so it runs unlocked.
    auto det = w.detector.detect(frame.image, frame.stamp_s, frame.q_ground_body, frame.height_m);
    if (det) {
      std::lock_guard<std::mutex> out_lock(out_mutex_);
      out_.push_back(*det);
    }
    lock.lock();
    w.busy = false;
    ++w.stats.processed;
    w.stats.detector = w.detector.stats();
    w.cv.notify_all();
  }
}

std::vector<PatternDetection> PerceptionRunner::take_detections() {
  std::lock_guard<std::mutex> lock(out_mutex_);
  std::vector<PatternDetection> out;
  out.swap(out_);
  return out;
}

void PerceptionRunner::wait_idle() {
  for (auto& w : workers_) {
    std::unique_lock<std::mutex> lock(w->mutex);
    w->cv.wait(lock, [&] { return !w->mailbox.has_value() && !w->busy; });
  }
}

WorkerStats PerceptionRunner::stats(int camera_id) const {
  for (const auto& w : workers_) {
    if (w->detector.camera().id != camera_id) continue;
    std::lock_guard<std::mutex> lock(w->mutex);
    return w->stats;
  }
  return {};
}

long PerceptionRunner::unknown_camera_frames() const {
  std::lock_guard<std::mutex> lock(out_mutex_);
  return unknown_camera_;
}

}  // namespace autonomy::perception
