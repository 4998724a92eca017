// The attached-object check on frames the rig renders (rig/render: the sun, the MAV's
// shadow, sensor noise and white balance, the gripper's rod and magnet): a disk of each
// colour hanging from the magnet as the rig draws it in flight (the magnet on its ball
// joint, level, swung a few centimetres), from just after the lift to the transfer
// height, the MAV tilted as it accelerates, over sand and over the arena's paint. The
// check must say "attached" for the held colour and only for it, and "not attached"
// with nothing held, nor over the disk still on the ground after a failed pick.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <random>
#include <utility>

#include "autonomy/perception/object_detector.hpp"
#include "autonomy/perception_tool/camera_catalogue.hpp"
#include "rig/render/camera_config.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/sensor_effects.hpp"
#include "rig/render/treasure_hunt.hpp"

namespace {

namespace ap = autonomy::perception;
namespace rr = rig::render;
const std::string kModels = std::string(HILRIG_TEST_SOURCE_DIR) + "/models";

struct Renderings {
  rr::GroundAppearance ground =
      rr::load_ground_appearance(kModels + "/render/arena_appearance.yaml");
  rr::TreasureHuntLook look =
      rr::load_treasure_hunt_look(kModels + "/render/treasure_hunt_scene.yaml");
  rr::CameraConfig camera = rr::load_camera_config(kModels + "/cameras/picking_colour.yaml");
  rr::Renderer renderer{camera, ground};

  // The MAV at `mav` holding a disk of `colour` (none: nothing held), its magnet swung
  // `swing_body_m` from hanging straight down.
  cv::Mat frame(const rr::Pose& mav, std::optional<rr::DiskColour> colour,
                const Eigen::Vector3d& swing_body_m, std::uint64_t seed, double exposure_s,
                const std::array<double, 3>& white_balance,
                std::optional<std::pair<rr::DiskColour, Eigen::Vector2d>> below = {}) {
    rr::Scene scene;
    rr::add_mav_shadow(scene, mav.p_world_m, look.mav_diameter_m);
    if (below) rr::add_treasure_disk(scene, look, below->first, below->second);
    if (colour)
      rr::add_held_disk(scene, mav, rr::kDefaultMagnetBody_m + swing_body_m, look.disk_diameter_m,
                        look.disk(*colour), &look.gripper);
    rr::SensorSimulator sensor(camera, seed);
    sensor.set_state(exposure_s, white_balance);
    rr::Image image;
    rr::FrameTruth truth;
    const auto exposure =
        sensor.begin_frame(camera.lens.width_px, camera.lens.height_px, 3, image, truth);
    renderer.render(scene, mav, exposure, image);
    return cv::Mat(image.height, image.width, CV_8UC3, image.data.data(),
                   static_cast<std::size_t>(image.stride))
        .clone();
  }
};

TEST(AttachedCheckOnRender, EachHeldColourIsSeenAndNoOtherAndNothingWhenEmpty) {
  Renderings r;
  autonomy::perception_tool::CameraCatalogue cameras(kModels);
  const auto config =
      ap::load_object_perception_config(kModels + "/autonomy/object_perception.yaml");
  ap::ObjectDetector det(cameras.get("picking_colour").model, config);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const char* names[] = {"red", "green", "blue", "yellow"};
  constexpr int kPoses = 32;
  for (int c = 0; c < 4; ++c) {
    const int index = config.colours.index_of(names[c]);
    ASSERT_GE(index, 0) << names[c];
    int seen = 0, other_colour = 0, empty = 0, failed = 0;
    for (int i = 0; i < kPoses; ++i) {
      rr::Pose mav;
      // Over the arena's middle (its paint) and beside it, 1.5 m to 8 m up.
      mav.p_world_m = {8.0 * unit(rng), 6.0 * unit(rng), 1.5 + 3.25 * (1.0 + unit(rng))};
      mav.q_world_body = Eigen::AngleAxisd(3.2 * unit(rng), Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(0.17 * unit(rng), Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(0.17 * unit(rng), Eigen::Vector3d::UnitX());
      const Eigen::Vector3d swing(0.05 * unit(rng), 0.05 * unit(rng), 0.0);
      // Auto exposure anywhere in its range, white balance anywhere its walk may drift
      // over a 20-minute hunt (models/cameras/picking_colour.yaml's bounds).
      const auto& sensor = r.camera.sensor;
      const double exposure_s =
          sensor.exposure_min_s *
          std::pow(sensor.exposure_max_s / sensor.exposure_min_s, 0.5 + 0.5 * unit(rng));
      const double wb = sensor.white_balance_max_log;
      const std::array<double, 3> balance{std::exp(wb * unit(rng)), 1.0, std::exp(wb * unit(rng))};
      const cv::Mat held =
          r.frame(mav, static_cast<rr::DiskColour>(c), swing, 10 + i, exposure_s, balance);
      seen += det.attached(held, index).attached;
      for (int o = 0; o < 4; ++o)
        if (o != c) other_colour += det.attached(held, config.colours.index_of(names[o])).attached;
      empty += det.attached(r.frame(mav, std::nullopt, swing, 100 + i, exposure_s, balance), index)
                   .attached;
      // A pick that failed: the disk still on the ground under the MAV, 1.5 m to 4 m below.
      rr::Pose low = mav;
      low.p_world_m.z() = std::min(mav.p_world_m.z(), 4.0);
      const Eigen::Vector2d under =
          low.p_world_m.head<2>() + Eigen::Vector2d(0.3 * unit(rng), 0.3 * unit(rng));
      failed += det.attached(r.frame(low, std::nullopt, swing, 200 + i, exposure_s, balance,
                                     std::make_pair(static_cast<rr::DiskColour>(c), under)),
                             index)
                    .attached;
    }
    std::printf(
        "%-6s attached %d/%d, as another colour %d, with nothing held %d, over the disk "
        "not held %d\n",
        names[c], seen, kPoses, other_colour, empty, failed);
    EXPECT_GE(seen, kPoses - 1) << names[c];
    EXPECT_EQ(other_colour, 0) << names[c];
    EXPECT_EQ(empty, 0) << names[c];
    EXPECT_EQ(failed, 0) << names[c] << ": a failed pick taken for a disk held";
  }
}

}  // namespace
