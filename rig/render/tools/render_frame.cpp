// render_frame: renders one frame of a camera to PNG, with its label image.
//   build/bin/render_frame --camera models/cameras/landing_front.yaml
//       --x 20 --y -22 --z 8 --yaw-deg 30 --out /tmp/front.png
// The landing scene (--scene landing, the default) holds the landing vehicle at
// (--vehicle-x, --vehicle-y), a few disks, an orange object, the drop box and another MAV.
// The treasure hunt scene (Challenge 3) is laid out around the MAV's (x, y):
//   build/bin/render_frame --camera models/cameras/picking_colour.yaml --scene treasure_hunt
//       --x -6 --y -9 --z 4 --yaw-deg 12 --held blue --out /tmp/c3.png
// (treasure_hunt_example.hpp: 13 disks, three on moving bases, two orange objects, the drop
// box, the start zone's corner, two other MAVs 2 m below and above), the shadows of all
// three MAVs and, with --held, the disk under the gripper (the look:
// models/render/treasure_hunt_scene.yaml).
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <iostream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

#include "rig/render/camera_faults.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/sensor_effects.hpp"
#include "rig/render/treasure_hunt.hpp"
#include "treasure_hunt_example.hpp"

// Grey level per label in the label image: label number times this (13 labels fit in 255).
constexpr int kLabelStep = 18;

int main(int argc, char** argv) {
  using namespace rig::render;
  CLI::App app{"Render one camera frame of the arena to PNG"};
  std::string camera_file, appearance_file = "models/render/arena_appearance.yaml",
                           pattern_file = "models/arenas/landing_pattern.yaml", out = "frame.png",
                           scene_name = "landing",
                           look_file = "models/render/treasure_hunt_scene.yaml", held = "none";
  double x = 20, y = -22, z = 8, yaw_deg = 30, pitch_deg = 0, roll_deg = 0, scale = 1.0;
  double vx = 26, vy = -19, vyaw_deg = 20;
  bool cable = false;
  std::uint64_t seed = 1;
  app.add_option("--camera", camera_file, "camera file (models/cameras/*.yaml)")->required();
  app.add_option("--appearance", appearance_file, "arena appearance file");
  app.add_option("--pattern", pattern_file, "landing pattern file");
  app.add_option("--scene", scene_name, "landing or treasure_hunt (Challenge 3)")
      ->check(CLI::IsMember({"landing", "treasure_hunt"}));
  app.add_option("--look", look_file, "treasure hunt look file");
  app.add_option("--held", held, "treasure hunt: the disk held by the gripper")
      ->check(CLI::IsMember({"none", "red", "green", "blue", "yellow"}));
  app.add_option("--x", x, "MAV x [m]");
  app.add_option("--y", y, "MAV y [m]");
  app.add_option("--z", z, "MAV height [m]");
  app.add_option("--yaw-deg", yaw_deg, "MAV yaw [deg]");
  app.add_option("--pitch-deg", pitch_deg, "MAV pitch [deg] (nose down positive)");
  app.add_option("--roll-deg", roll_deg, "MAV roll [deg]");
  app.add_option("--vehicle-x", vx, "landing vehicle x [m]");
  app.add_option("--vehicle-y", vy, "landing vehicle y [m]");
  app.add_option("--vehicle-yaw-deg", vyaw_deg, "landing vehicle heading [deg]");
  app.add_option("--scale", scale, "resolution scale factor");
  app.add_option("--seed", seed, "sensor noise seed");
  app.add_flag("--cable", cable, "add a cable over the lens (occlusion fault)");
  app.add_option("--out", out, "output PNG (labels go to OUT.labels.png)");
  CLI11_PARSE(app, argc, argv);
  try {
    const double deg = std::numbers::pi / 180;
    const auto camera = load_camera_config(camera_file, scale);
    auto ground = load_ground_appearance(appearance_file);
    const auto pattern = load_landing_pattern(pattern_file);
    Pose mav;
    mav.p_world_m = {x, y, z};
    mav.q_world_body = Eigen::AngleAxisd(yaw_deg * deg, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(pitch_deg * deg, Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(roll_deg * deg, Eigen::Vector3d::UnitX());
    Scene scene;
    if (scene_name == "landing") {
      add_landing_vehicle(scene, pattern, {vx, vy}, vyaw_deg * deg);
      const Colour colours[] = {
          {0.8f, 0.1f, 0.1f}, {0.1f, 0.6f, 0.2f}, {0.1f, 0.2f, 0.8f}, {0.9f, 0.8f, 0.1f}};
      for (int i = 0; i < 8; ++i)
        add_disk(scene, Eigen::Vector3d(x + 2 + i * 0.7, y + 3 - i * 0.4, 0.01), 0.2,
                 colours[i % 4]);
      add_flat_object(scene, Eigen::Vector3d(x + 4, y + 6, 0.1), 0.5, 2.0, 0.2,
                      {0.95f, 0.45f, 0.05f});
      add_drop_box(scene, {x + 9, y + 1}, 0.2, 1.0, 0.3, {0.6f, 0.6f, 0.65f});
      add_mav(scene, Eigen::Vector3d(x + 6, y - 2, z - 3), 0.65, {0.1f, 0.1f, 0.1f});
    } else {
      const TreasureHuntLook look = load_treasure_hunt_look(look_file);
      example::add_treasure_hunt_example(scene, ground, look, {x, y}, z);
      add_mav_shadow(scene, mav.p_world_m, look.mav_diameter_m);  // the camera's own MAV
      if (held != "none") {
        const DiskColour colour = held == "red"     ? DiskColour::red
                                  : held == "green" ? DiskColour::green
                                  : held == "blue"  ? DiskColour::blue
                                                    : DiskColour::yellow;
        add_treasure_held_disk(scene, look, colour, mav);
      }
    }
    Renderer renderer(camera, ground);
    RadianceImage radiance;
    std::vector<Label> labels;
    const auto stats = renderer.render(scene, mav, radiance, &labels);
    SensorSimulator sensor(camera, seed);
    Image image;
    FrameTruth truth;
    sensor.expose(radiance, image, truth);
    if (cable) {
      Occlusion o;
      o.p0 = {0.1, 0.0};
      o.p1 = {0.3, 0.6};
      o.p2 = {0.05, 1.0};
      truth.occluded_fraction = apply_occlusions(image, {o});
    }
    const int type = image.format == PixelFormat::rgb8 ? CV_8UC3 : CV_8UC1;
    cv::Mat mat(image.height, image.width, type, image.data.data(), image.stride);
    cv::Mat bgr;
    if (type == CV_8UC3) {
      cv::Mat channels[3];
      cv::split(mat, channels);
      std::swap(channels[0], channels[2]);
      cv::merge(channels, 3, bgr);
    } else {
      bgr = mat;
    }
    cv::imwrite(out, bgr);
    cv::Mat label_mat(image.height, image.width, CV_8UC1);
    for (std::size_t i = 0; i < labels.size(); ++i)
      label_mat.data[i] = static_cast<std::uint8_t>(static_cast<int>(labels[i]) * kLabelStep);
    cv::imwrite(out + ".labels.png", label_mat);
    std::cout << "wrote " << out << ": glints " << stats.glint_pixels << ", exposure "
              << truth.exposure_s << " s, occluded " << truth.occluded_fraction << "\n";
  } catch (const std::exception& e) {
    std::cerr << "render_frame: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
