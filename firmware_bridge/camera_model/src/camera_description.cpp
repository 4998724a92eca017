#include "firmware_bridge/camera_model/camera_description.hpp"

#include <numbers>

#include "firmware_bridge/params/parameter_file.hpp"

namespace firmware_bridge::camera_model {

using firmware_bridge::params::ParameterNode;

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;

LensModel load_lens(const ParameterNode& node) {
  LensModel lens;
  const std::string model = node.choice("model", {"equidistant", "radtan"});
  lens.type = model == "equidistant" ? LensType::equidistant : LensType::radtan;
  lens.width_px = static_cast<int>(node.integer("width_px", 16, 16384));
  lens.height_px = static_cast<int>(node.integer("height_px", 16, 16384));
  lens.fx_px = node.number("fx_px", 1.0, 1e5);
  lens.fy_px = node.number("fy_px", 1.0, 1e5);
  lens.cx_px = node.number("cx_px");
  lens.cy_px = node.number("cy_px");
  lens.max_half_angle_rad = node.number("max_half_angle_deg", 1.0, 120.0) * kDeg;
  if (lens.type == LensType::equidistant) {
    const char* keys[] = {"k1", "k2", "k3", "k4"};
    for (int i = 0; i < 4; ++i) lens.distortion[i] = node.number(keys[i]);
  } else {
    const char* keys[] = {"k1", "k2", "p1", "p2", "k3"};
    for (int i = 0; i < 5; ++i) lens.distortion[i] = node.number(keys[i]);
  }
  return lens;
}

CameraMount load_mount(const ParameterNode& node) {
  const auto p = node.numbers("p_body_m", 3);
  return make_mount(Eigen::Vector3d(p[0], p[1], p[2]), node.number("yaw_deg", -180, 180) * kDeg,
                    node.number("pitch_down_deg", -90, 90) * kDeg,
                    node.number("roll_deg", -180, 180) * kDeg);
}

}  // namespace

CameraDescription load_camera_description(const ParameterNode& cam, double scale) {
  CameraDescription c;
  c.name = cam.text("name");
  c.camera_id = static_cast<std::uint16_t>(cam.integer("camera_id", 0, 65535));
  c.format = cam.choice("pixel_format", {"mono8", "rgb8"}) == "rgb8" ? PixelFormat::rgb8
                                                                     : PixelFormat::mono8;
  c.rate_hz = cam.number("rate_hz", 0.1, 1000.0);
  c.lens = load_lens(cam.child("lens"));
  if (scale != 1.0) c.lens = c.lens.scaled(scale);
  c.mount = load_mount(cam.child("mount"));
  return c;
}

CameraDescription load_camera_description(const std::filesystem::path& path, double scale) {
  return load_camera_description(ParameterNode::load_file(path).child("camera"), scale);
}

}  // namespace firmware_bridge::camera_model
