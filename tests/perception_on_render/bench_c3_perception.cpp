// Challenge 3 perception speed on frames the rig renders (Google Benchmark, one
// core): the object detector on the whole frame at the exploration height (4 m)
// and at 2 m and 8 m, in tracking mode (one colour, a window around the disk),
// the attached-object check, and the drop box from 8 m. Goals (issue 17): >= 40
// frames/s full frame and >= 200 frames/s tracking at 1920 x 1200.
//   build/bench/bench_c3_perception --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "autonomy/perception/drop_box_detector.hpp"
#include "autonomy/perception/object_detector.hpp"
#include "autonomy/perception_tool/camera_catalogue.hpp"
#include "rig/render/camera_config.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/sensor_effects.hpp"
#include "rig/render/treasure_hunt.hpp"

namespace {

namespace ap = autonomy::perception;
namespace rr = rig::render;
const std::string kModels = std::string(HILRIG_SOURCE_DIR) + "/models";
const Eigen::Matrix3d kGroundFromWorld = Eigen::Vector3d(1, -1, -1).asDiagonal();
const Eigen::Matrix3d kFluFromFrd = Eigen::Vector3d(1, -1, -1).asDiagonal();

// One rendered frame of the picking camera, the MAV at `height_m` over four disks,
// an orange object, painted lines (the figure-eight's crossing) and the drop box.
struct Frame {
  cv::Mat rgb;
  Eigen::Quaterniond q_ground_body;
  double height_m;
  Eigen::Vector3d p_red_rel_ground_m;
};

Frame render(double height_m) {
  rr::GroundAppearance ground =
      rr::load_ground_appearance(kModels + "/render/arena_appearance.yaml");
  const rr::TreasureHuntLook look =
      rr::load_treasure_hunt_look(kModels + "/render/treasure_hunt_scene.yaml");
  const rr::CameraConfig camera = rr::load_camera_config(kModels + "/cameras/picking_colour.yaml");
  rr::Renderer renderer(camera, ground);
  rr::Pose mav;
  mav.p_world_m = {0.5, 0.3, height_m};  // over the figure-eight's crossing lines
  mav.q_world_body = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  const double k = height_m / 4;
  rr::Scene scene;
  rr::add_treasure_disk(scene, look, rr::DiskColour::red, {0.5 + 0.8 * k, 0.3 + 0.5 * k});
  rr::add_treasure_disk(scene, look, rr::DiskColour::green, {0.5 - 1.0 * k, 0.3 + 0.9 * k});
  rr::add_treasure_disk(scene, look, rr::DiskColour::blue, {0.5 + 0.2 * k, 0.3 - 1.2 * k});
  rr::add_treasure_disk(scene, look, rr::DiskColour::yellow, {0.5 - 1.5 * k, 0.3 - 0.6 * k});
  rr::add_orange_object(scene, look, {0.5 + 1.6 * k, 0.3 - 0.2 * k}, 1.2);
  rr::add_treasure_drop_box(scene, look, {0.5 - 0.3 * k, 0.3 + 0.1 * k}, 0.3);
  rr::add_mav_shadow(scene, mav.p_world_m, look.mav_diameter_m);
  rr::SensorSimulator sensor(camera, 7);
  rr::Image image;
  rr::FrameTruth truth;
  const auto exposure =
      sensor.begin_frame(camera.lens.width_px, camera.lens.height_px, 3, image, truth);
  renderer.render(scene, mav, exposure, image);
  Frame f;
  f.rgb = cv::Mat(image.height, image.width, CV_8UC3, image.data.data(),
                  static_cast<std::size_t>(image.stride))
              .clone();
  f.q_ground_body =
      Eigen::Quaterniond(kGroundFromWorld * mav.q_world_body.toRotationMatrix() * kFluFromFrd);
  f.height_m = height_m;
  f.p_red_rel_ground_m =
      kGroundFromWorld * Eigen::Vector3d(0.8 * k, 0.5 * k, look.disk_thickness_m - height_m);
  return f;
}

ap::CameraModel picking_camera() {
  autonomy::perception_tool::CameraCatalogue cameras(kModels);
  return cameras.get("picking_colour").model;
}

void objects_full_frame(benchmark::State& state, double height_m) {
  const Frame f = render(height_m);
  ap::ObjectDetector det(picking_camera(), ap::load_object_perception_config(
                                               kModels + "/autonomy/object_perception.yaml"));
  ap::ObjectFrameResult r;
  for (auto _ : state) {
    r = det.detect(f.rgb, f.q_ground_body, f.height_m);
    benchmark::DoNotOptimize(r.detections.data());
  }
  state.counters["objects"] = static_cast<double>(r.detections.size());
  state.counters["view_kpx"] = r.view_size.area() / 1e3;
  state.counters["transform_ms"] = r.transform_ms;
  state.counters["likelihood_ms"] = r.likelihood_ms;
  state.counters["blobs_ms"] = r.blobs_ms;
  state.counters["roi_kpx"] = r.roi_pixels / 1e3;
  state.counters["mser_regions"] = r.mser_regions;
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_objects_full_frame_2m(benchmark::State& s) {
  objects_full_frame(s, 2.0);
}
void BM_objects_full_frame_4m(benchmark::State& s) {
  objects_full_frame(s, 4.0);
}
void BM_objects_full_frame_8m(benchmark::State& s) {
  objects_full_frame(s, 8.0);
}

void BM_objects_tracking_4m(benchmark::State& state) {
  const Frame f = render(4.0);
  const auto cfg = ap::load_object_perception_config(kModels + "/autonomy/object_perception.yaml");
  ap::ObjectDetector det(picking_camera(), cfg);
  const int red = cfg.colours.index_of("red");
  std::size_t found = 0;
  for (auto _ : state) {
    det.track(red, f.p_red_rel_ground_m);
    found = det.detect(f.rgb, f.q_ground_body, f.height_m).detections.size();
    benchmark::DoNotOptimize(found);
  }
  state.counters["objects"] = static_cast<double>(found);
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_attached_check(benchmark::State& state) {
  const Frame f = render(4.0);
  const auto cfg = ap::load_object_perception_config(kModels + "/autonomy/object_perception.yaml");
  ap::ObjectDetector det(picking_camera(), cfg);
  for (auto _ : state) benchmark::DoNotOptimize(det.attached(f.rgb, 0).area_fraction);
}

void BM_drop_box_8m(benchmark::State& state) {
  const Frame f = render(8.0);
  ap::DropBoxDetector det(picking_camera(),
                          ap::load_drop_box_config(kModels + "/autonomy/drop_box.yaml"));
  bool found = false;
  for (auto _ : state) {
    found = det.detect(f.rgb, f.q_ground_body, f.height_m).has_value();
    benchmark::DoNotOptimize(found);
  }
  state.counters["found"] = found;
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_objects_full_frame_4m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_objects_full_frame_2m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_objects_full_frame_8m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_objects_tracking_4m)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_attached_check)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_drop_box_8m)->Unit(benchmark::kMillisecond);
