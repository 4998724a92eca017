// Frames per second of the renderer at full resolution on one core:
//   build/bench/bench_render --benchmark_counters_tabular=true
// On a busy machine: --benchmark_repetitions=10 --benchmark_min_time=0.5 (adds "_min"; its
// fps is the slowest repetition's, as min applies to every counter: take 1000 / CPU ms).
// Each camera renders a landing approach scene (vehicle with pattern, disks, a
// drop box, another MAV) from a moving, tilted MAV: the ray table is rotated per
// frame, nothing is precomputed for a pose. "render" is ray casting only,
// "frame" adds the sensor (exposure, vignetting, noise, quantisation), fused into
// the ray casting pass as CameraDevice runs it; "frame_landing_pair" is one bottom and
// one front frame (its fps counts both). picking_colour is the RGB camera.
// "frame_picking_colour_treasure_hunt" is the picking camera searching a Challenge 3 scene
// at 4 m (tools/treasure_hunt_example.hpp: 13 disks, three of them on moving bases, two
// orange objects, the drop box, the start zone's corner, two other MAVs; the shadows of all
// three MAVs), "_held" the same carrying a disk under the gripper (a sixth of the image).
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "../tools/treasure_hunt_example.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/sensor_effects.hpp"
#include "rig/render/treasure_hunt.hpp"

namespace {

using namespace rig::render;

std::filesystem::path models() {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  return std::filesystem::path(source ? source : HILRIG_SOURCE_DIR_DEFAULT) / "models";
}

struct Fixture {
  GroundAppearance ground = load_ground_appearance(models() / "render" / "arena_appearance.yaml");
  LandingPattern pattern = load_landing_pattern(models() / "arenas" / "landing_pattern.yaml");
  Scene scene;
  Fixture() {
    add_landing_vehicle(scene, pattern, {26.0, -19.0}, 0.4);
    for (int i = 0; i < 8; ++i)
      add_disk(scene, Eigen::Vector3d(20.0 + i, -16.0 + 0.5 * i, 0.01), 0.2, {0.8f, 0.1f, 0.1f});
    add_flat_object(scene, Eigen::Vector3d(24, -14, 0.1), 0.3, 2.0, 0.2, {0.95f, 0.45f, 0.05f});
    add_drop_box(scene, {30, -22}, 0.1, 1.0, 0.3, {0.6f, 0.6f, 0.65f});
    add_mav(scene, Eigen::Vector3d(28, -17, 5), 0.65, {0.1f, 0.1f, 0.1f});
  }
};

Pose pose_at(int frame) {
  Pose p;
  const double t = frame * 0.025;
  p.p_world_m = Eigen::Vector3d(20.0 + 4.0 * t, -20.0 + 0.5 * t, 8.0 - 0.1 * t);
  p.q_world_body = Eigen::AngleAxisd(0.3 + 0.05 * t, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(0.05 * std::sin(t), Eigen::Vector3d::UnitX());
  return p;
}

void run(benchmark::State& state, const char* camera_name, bool with_sensor) {
  static Fixture fixture;
  const auto camera =
      load_camera_config(models() / "cameras" / (std::string(camera_name) + ".yaml"));
  Renderer renderer(camera, fixture.ground);
  SensorSimulator sensor(camera, 1);
  RadianceImage radiance;
  Image image;
  FrameTruth truth;
  int frame = 0;
  for (auto _ : state) {
    if (with_sensor) {  // as CameraDevice does it: the sensor fused into the ray casting pass
      sensor.advance(0.025);
      const FrameExposure exposure = sensor.begin_frame(renderer.width(), renderer.height(),
                                                        renderer.channels(), image, truth);
      renderer.render(fixture.scene, pose_at(frame++ % 400), exposure, image);
    } else {
      renderer.render(fixture.scene, pose_at(frame++ % 400), radiance);
    }
    benchmark::DoNotOptimize(radiance.data.data());
    benchmark::DoNotOptimize(image.data.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["Mpx"] = camera.lens.width_px * camera.lens.height_px / 1e6;
}

// The landing MAV's two cameras, one complete frame each per iteration: the cost the
// issue's goal is about (two 40 Hz mono cameras on one core, i.e. a pair in 25 ms, with
// headroom). Each camera keeps its own sensor, as in the rig.
void BM_frame_landing_pair_mono(benchmark::State& state) {
  static Fixture fixture;
  struct Camera {
    CameraConfig config;
    Renderer renderer;
    SensorSimulator sensor;
    Image image;
    Camera(const char* name, const GroundAppearance& ground)
        : config(load_camera_config(models() / "cameras" / (std::string(name) + ".yaml"))),
          renderer(config, ground),
          sensor(config, 1) {}
  };
  Camera bottom("landing_bottom", fixture.ground), front("landing_front", fixture.ground);
  FrameTruth truth;
  int frame = 0;
  for (auto _ : state) {
    const Pose pose = pose_at(frame++ % 400);
    for (Camera* c : {&bottom, &front}) {
      c->sensor.advance(0.025);
      const FrameExposure exposure = c->sensor.begin_frame(
          c->renderer.width(), c->renderer.height(), c->renderer.channels(), c->image, truth);
      c->renderer.render(fixture.scene, pose, exposure, c->image);
      benchmark::DoNotOptimize(c->image.data.data());
    }
  }
  state.counters["fps"] = benchmark::Counter(2.0 * static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}

// A Challenge 3 scene around `kC3Centre` over the tangent of the figure eight, next to the
// start zone's corner, with the arena's sun (60 deg elevation).
const Eigen::Vector2d kC3Centre(-6.0, -9.0);

struct TreasureHuntFixture {
  GroundAppearance ground = load_ground_appearance(models() / "render" / "arena_appearance.yaml");
  TreasureHuntLook look = load_treasure_hunt_look(models() / "render" / "treasure_hunt_scene.yaml");
  Scene scene;
  TreasureHuntFixture() { example::add_treasure_hunt_example(scene, ground, look, kC3Centre, 4.0); }
};

// Searching at 4 m, sweeping 3 m to and fro across the layout at 0.6 m/s (a frame every
// 25 ms), turning slowly, tilted a few degrees.
Pose treasure_hunt_pose_at(int frame) {
  const double t = frame * 0.025;
  const double phase = std::fmod(t, 10.0);
  const double across = 0.6 * (phase < 5.0 ? phase - 2.5 : 7.5 - phase);
  Pose p;
  p.p_world_m = Eigen::Vector3d(kC3Centre.x() + 0.3 * std::sin(0.5 * t), kC3Centre.y() + across,
                                4.0 + 0.1 * std::sin(t));
  p.q_world_body = Eigen::AngleAxisd(0.2 + 0.03 * t, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(0.06 * std::cos(0.7 * t), Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(0.04 * std::sin(0.9 * t), Eigen::Vector3d::UnitX());
  return p;
}

void run_treasure_hunt(benchmark::State& state, bool held) {
  static TreasureHuntFixture fixture;
  const auto camera = load_camera_config(models() / "cameras" / "picking_colour.yaml");
  Renderer renderer(camera, fixture.ground);
  SensorSimulator sensor(camera, 1);
  Image image;
  FrameTruth truth;
  Scene scene;
  int frame = 0;
  for (auto _ : state) {
    const Pose pose = treasure_hunt_pose_at(frame++ % 400);
    scene = fixture.scene;  // the own MAV's shadow and held disk move with it
    add_mav_shadow(scene, pose.p_world_m, fixture.look.mav_diameter_m);
    if (held) add_treasure_held_disk(scene, fixture.look, DiskColour::blue, pose);
    sensor.advance(0.025);
    const FrameExposure exposure =
        sensor.begin_frame(renderer.width(), renderer.height(), renderer.channels(), image, truth);
    renderer.render(scene, pose, exposure, image);
    benchmark::DoNotOptimize(image.data.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["primitives"] = static_cast<double>(scene.patches.size() + scene.walls.size());
}

void BM_frame_picking_colour_treasure_hunt(benchmark::State& s) {
  run_treasure_hunt(s, false);
}
void BM_frame_picking_colour_treasure_hunt_held(benchmark::State& s) {
  run_treasure_hunt(s, true);
}

// With --benchmark_repetitions the fastest repetition is reported too: on a shared
// machine it is the figure least disturbed by other processes.
double min_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

void BM_render_landing_bottom_mono(benchmark::State& s) {
  run(s, "landing_bottom", false);
}
void BM_render_landing_front_mono(benchmark::State& s) {
  run(s, "landing_front", false);
}
void BM_render_picking_colour_rgb(benchmark::State& s) {
  run(s, "picking_colour", false);
}
void BM_frame_landing_bottom_mono(benchmark::State& s) {
  run(s, "landing_bottom", true);
}
void BM_frame_landing_front_mono(benchmark::State& s) {
  run(s, "landing_front", true);
}
void BM_frame_picking_colour_rgb(benchmark::State& s) {
  run(s, "picking_colour", true);
}

BENCHMARK(BM_render_landing_bottom_mono)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of);
BENCHMARK(BM_render_landing_front_mono)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of);
BENCHMARK(BM_render_picking_colour_rgb)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of);
BENCHMARK(BM_frame_landing_bottom_mono)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of);
BENCHMARK(BM_frame_landing_front_mono)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of);
BENCHMARK(BM_frame_picking_colour_rgb)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of);
BENCHMARK(BM_frame_landing_pair_mono)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of);

BENCHMARK(BM_frame_picking_colour_treasure_hunt)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of);
BENCHMARK(BM_frame_picking_colour_treasure_hunt_held)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->ComputeStatistics("min", min_of);

}  // namespace
