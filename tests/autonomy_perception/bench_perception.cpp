// Detection and tracking rates at 1920x1200 on one core (issue 8 goals: full
// detection >= 40 Hz, tracking >= 100 Hz; paper: 28-38 Hz and 30-40 Hz on an
// i7-6500U). Run: build/bench/bench_perception
// The scene: sandy ground, two painted lines, rings of other sizes, and the
// pattern; the MAV at the given height, slightly tilted.
#include <benchmark/benchmark.h>

#include <opencv2/core/utility.hpp>
#include <stdexcept>

#include "autonomy/perception/pattern_detector.hpp"
#include "synthetic_scene.hpp"

namespace {

using namespace autonomy::perception;
using perception_test::PlanarObject;

struct Scene {
  PerceptionConfig cfg;
  perception_test::BodyPose pose;
  cv::Mat image;
};

Scene make_scene(int camera, double height_m) {
  cv::setNumThreads(1);  // one core: no OpenCV worker threads
  Scene s;
  s.cfg = perception_test::repository_config();
  s.pose.p_ground_body_m = Eigen::Vector3d(0, 0, -height_m);
  s.pose.q_ground_body = perception_test::attitude(0.05, -0.08, 0.4);
  const Eigen::Vector2d centre =
      camera == 0 ? Eigen::Vector2d(1.5, -2.0) : Eigen::Vector2d(6.0, 3.0);
  std::vector<PlanarObject> objects;
  PlanarObject line;
  line.kind = PlanarObject::Kind::kPaintedLine;
  line.length_m = 15;
  line.centre_ned_m = {-2, 3};
  line.yaw_rad = 0.2;
  objects.push_back(line);
  line.centre_ned_m = {3, -5};
  line.yaw_rad = 1.7;
  objects.push_back(line);
  PlanarObject ring;
  ring.kind = PlanarObject::Kind::kRing;
  ring.outer_radius_m = 0.3;
  ring.width_m = 0.05;
  ring.centre_ned_m = {-3, -3};
  objects.push_back(ring);
  objects.push_back(perception_test::landing_pattern(s.cfg.pattern, centre, 0.3));
  perception_test::RenderOptions ro;
  ro.seed = 11;
  s.image = perception_test::render(s.cfg.cameras[camera], s.pose, s.cfg.pattern, objects, ro);
  return s;
}

void detection(benchmark::State& state) {
  const int camera = static_cast<int>(state.range(0));
  const Scene s = make_scene(camera, static_cast<double>(state.range(1)));
  PatternDetector det(s.cfg.cameras[camera], s.cfg.pattern, s.cfg.detector);
  long found = 0;
  for (auto _ : state) {
    det.reset();  // every frame a full detection
    found += det.detect(s.image, 0.0, s.pose.q_ground_body, s.pose.height_m()).has_value();
  }
  if (found != static_cast<long>(state.iterations())) state.SkipWithError("pattern not detected");
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["birdseye_px"] = det.view().image.total();
}

void tracking(benchmark::State& state) {
  const int camera = static_cast<int>(state.range(0));
  const Scene s = make_scene(camera, static_cast<double>(state.range(1)));
  PatternDetector det(s.cfg.cameras[camera], s.cfg.pattern, s.cfg.detector);
  if (!det.detect(s.image, 0.0, s.pose.q_ground_body, s.pose.height_m())) {
    state.SkipWithError("no first detection");
    return;
  }
  long tracked = 0;
  for (auto _ : state) {
    const auto d = det.detect(s.image, 0.0, s.pose.q_ground_body, s.pose.height_m());
    tracked += d && d->tracking;
  }
  if (tracked != static_cast<long>(state.iterations())) state.SkipWithError("track lost");
  state.counters["Hz"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["birdseye_px"] = det.view().image.total();
}

// Args: camera index (0 bottom fisheye, 1 front pinhole), body height [m].
BENCHMARK(detection)->Args({0, 4})->Args({0, 8})->Args({0, 12})->Args({1, 8})->Unit(
    benchmark::kMillisecond);
BENCHMARK(tracking)->Args({0, 4})->Args({0, 8})->Args({0, 12})->Args({1, 8})->Unit(
    benchmark::kMillisecond);

}  // namespace
