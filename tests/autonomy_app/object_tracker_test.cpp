// The onboard Challenge 3 perception end to end on frames the rig renders: a PNG
// sequence played through the file camera source, the attitude and height from a
// navigation history, and the sightings checked against where the scene put the
// disks and the box (field frame), not against another run of the detector.
#include "autonomy/app/object_tracker.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "autonomy/perception_tool/camera_catalogue.hpp"
#include "rig/render/camera_config.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/sensor_effects.hpp"
#include "rig/render/treasure_hunt.hpp"

namespace {

namespace fs = std::filesystem;
namespace rr = rig::render;
using autonomy::app::NavigationHistory;
using autonomy::app::NavigationSample;
using autonomy::app::ObjectTracker;
using autonomy::missions::PerceptionRequest;

const fs::path kModels = fs::path(HILRIG_TEST_SOURCE_DIR) / "models";
const firmware_bridge::field_frame::FieldFrame kField({24.4539, 54.3773, 5.0}, M_PI / 2);

struct Shot {
  double t_s;
  rr::Pose mav;
  bool held_red = false;
};

// Renders the shots into a PNG sequence (half resolution: a rig run at --camera-scale
// 0.5) over three disks and the drop box; returns the folder.
fs::path render_sequence(const std::string& name, const std::vector<Shot>& shots,
                         double scale = 0.5) {
  const fs::path dir = fs::path(HILRIG_TEST_BINARY_DIR) / "object_tracker_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  rr::GroundAppearance ground =
      rr::load_ground_appearance(kModels / "render/arena_appearance.yaml");
  const auto look = rr::load_treasure_hunt_look(kModels / "render/treasure_hunt_scene.yaml");
  rr::CameraConfig camera = rr::load_camera_config(kModels / "cameras/picking_colour.yaml");
  camera.lens = camera.lens.scaled(scale);
  rr::Renderer renderer(camera, ground);
  rr::SensorSimulator sensor(camera, 3);
  std::ofstream csv(dir / "frames.csv");
  csv << "sequence,timestamp_us,camera_id,exposure_us,file\n";
  for (std::size_t i = 0; i < shots.size(); ++i) {
    rr::Scene scene;
    rr::add_treasure_disk(scene, look, rr::DiskColour::red, {10.0, 5.0});
    rr::add_treasure_disk(scene, look, rr::DiskColour::blue, {11.2, 4.1});
    rr::add_treasure_disk(scene, look, rr::DiskColour::yellow, {9.1, 6.0});
    rr::add_treasure_drop_box(scene, look, {41.5, 23.5}, 0.3);
    rr::add_mav_shadow(scene, shots[i].mav.p_world_m, look.mav_diameter_m);
    if (shots[i].held_red)
      rr::add_treasure_held_disk(scene, look, rr::DiskColour::red, shots[i].mav);
    rr::Image image;
    rr::FrameTruth truth;
    const auto exposure =
        sensor.begin_frame(camera.lens.width_px, camera.lens.height_px, 3, image, truth);
    renderer.render(scene, shots[i].mav, exposure, image);
    cv::Mat rgb(image.height, image.width, CV_8UC3, image.data.data(),
                static_cast<std::size_t>(image.stride)),
        bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    char file[32];  // (not string concatenation: GCC 12's -Wrestrict misfires on it)
    std::snprintf(file, sizeof file, "f%zu.png", i);
    cv::imwrite((dir / file).string(), bgr);
    csv << i << "," << static_cast<long long>(shots[i].t_s * 1e6) << ",0,4000," << file << "\n";
  }
  return dir;
}

rr::Pose pose(double x, double y, double z, double yaw = 0.3) {
  rr::Pose p;
  p.p_world_m = {x, y, z};
  p.q_world_body = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(0.04, Eigen::Vector3d::UnitX());
  return p;
}

ObjectTracker tracker(const fs::path& dir, bool synchronous) {
  autonomy::perception_tool::CameraCatalogue cameras(kModels);
  return ObjectTracker(
      cameras.get("picking_colour").model,
      autonomy::perception::load_object_perception_config(kModels /
                                                          "autonomy/object_perception.yaml"),
      autonomy::perception::load_drop_box_config(kModels / "autonomy/drop_box.yaml"),
      "file://" + dir.string(), kField, NavigationHistory(1.0, 0.02), synchronous);
}

void add_navigation(ObjectTracker& t, const Shot& s) {
  // The broadcast: attitude NED/FRD, position in the field frame, barometric height.
  for (double dt : {-0.01, 0.0, 0.01})
    t.add_navigation({s.t_s + dt, kField.q_ned_frd(s.mav.q_world_body), s.mav.p_world_m});
}

TEST(ObjectTracker, ReportsTheDisksWhereTheSceneHasThemInTheFieldFrame) {
  const std::vector<Shot> shots{{1.0, pose(10.3, 5.2, 4.0)}, {1.1, pose(10.2, 5.1, 4.0)}};
  ObjectTracker t = tracker(render_sequence("explore", shots), true);
  t.set_request({PerceptionRequest::Mode::all_colours, "", {}, false});
  add_navigation(t, shots[0]);
  // Synchronous: the frame at 1.1 s waits for the step at its broadcast.
  auto step = t.step(1.05, 0.0);
  EXPECT_EQ(t.stats().processed, 1);
  add_navigation(t, shots[1]);
  const auto later = t.step(1.1, 0.0);
  EXPECT_EQ(t.stats().processed, 2);
  step.objects.insert(step.objects.end(), later.objects.begin(), later.objects.end());
  const std::map<std::string, std::array<double, 2>> truth{
      {"red", {10.0, 5.0}}, {"blue", {11.2, 4.1}}, {"yellow", {9.1, 6.0}}};
  ASSERT_EQ(step.objects.size(), 6u);
  for (const auto& s : step.objects) {
    ASSERT_TRUE(truth.count(s.colour)) << s.colour;
    const auto& p = truth.at(s.colour);
    EXPECT_LT(std::hypot(s.p_world_m[0] - p[0], s.p_world_m[1] - p[1]), 0.05) << s.colour;
    EXPECT_TRUE(s.pickable);
  }
}

TEST(ObjectTracker, TracksOneColourAndChecksTheHeldDisk) {
  const std::vector<Shot> shots{{2.0, pose(10.1, 5.1, 2.0)}, {2.1, pose(10.0, 5.0, 3.0), true}};
  ObjectTracker t = tracker(render_sequence("track", shots), true);
  t.set_request({PerceptionRequest::Mode::track_colour, "red", {10.0, 5.0}, false});
  add_navigation(t, shots[0]);
  const auto tracked = t.step(2.0, 0.0);
  ASSERT_EQ(tracked.objects.size(), 1u);
  EXPECT_EQ(tracked.objects[0].colour, "red");
  EXPECT_LT(
      std::hypot(tracked.objects[0].p_world_m[0] - 10.0, tracked.objects[0].p_world_m[1] - 5.0),
      0.05);
  EXPECT_FALSE(tracked.attached.has_value());  // not asked
  t.set_request({PerceptionRequest::Mode::none, "red", {}, true});
  add_navigation(t, shots[1]);
  const auto carried = t.step(2.1, 0.0);
  ASSERT_TRUE(carried.attached.has_value());
  EXPECT_TRUE(*carried.attached);
  EXPECT_TRUE(carried.objects.empty());
}

TEST(ObjectTracker, FindsTheDropBoxAndCountsFramesWithoutState) {
  const std::vector<Shot> shots{{3.0, pose(41.9, 23.3, 8.0)}, {3.5, pose(41.9, 23.3, 8.0)}};
  const fs::path dir = render_sequence("box", shots);
  ObjectTracker t = tracker(dir, true);
  t.set_request({PerceptionRequest::Mode::drop_box, "", {}, false});
  add_navigation(t, shots[0]);
  const auto found = t.step(3.0, 0.0);
  ASSERT_TRUE(found.drop_box_world_m.has_value());
  EXPECT_LT(std::hypot((*found.drop_box_world_m)[0] - 41.5, (*found.drop_box_world_m)[1] - 23.5),
            0.15);
  // The second frame's stamp lies beyond the history: not processed, counted.
  const auto none = t.step(3.5, 0.0);
  EXPECT_FALSE(none.drop_box_world_m.has_value());
  EXPECT_EQ(t.stats().frames_no_state, 1);

  // Asynchronous (the aircraft): of the frames waiting at a step only the newest counts.
  ObjectTracker a = tracker(dir, false);
  a.set_request({PerceptionRequest::Mode::drop_box, "", {}, false});
  add_navigation(a, shots[0]);
  add_navigation(a, shots[1]);
  const auto newest = a.step(3.5, 0.0);
  EXPECT_EQ(a.stats().frames_skipped, 1);
  EXPECT_EQ(a.stats().processed, 1);
  EXPECT_TRUE(newest.drop_box_world_m.has_value());
}

}  // namespace
