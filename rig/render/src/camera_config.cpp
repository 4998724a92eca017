#include "rig/render/camera_config.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::render {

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

SensorModel load_sensor(const ParameterNode& n) {
  SensorModel s;
  s.exposure_nominal_s = n.number("exposure_nominal_s", 1e-6, 1.0);
  s.exposure_min_s = n.number("exposure_min_s", 1e-6, 1.0);
  s.exposure_max_s = n.number("exposure_max_s", s.exposure_min_s, 1.0);
  s.exposure_walk_per_sqrt_s = n.number("exposure_walk_per_sqrt_s", 0.0, 10.0);
  s.gain = n.number("gain", 0.01, 100.0);
  s.white_balance_walk_per_sqrt_s = n.number("white_balance_walk_per_sqrt_s", 0.0, 10.0);
  s.white_balance_max_log = n.number("white_balance_max_log", 0.0, 2.0);
  s.read_noise_dn = n.number("read_noise_dn", 0.0, 100.0);
  s.shot_noise_dn_per_dn = n.number("shot_noise_dn_per_dn", 0.0, 100.0);
  s.vignetting_k1 = n.number("vignetting_k1", -1.0, 1.0);
  s.vignetting_k2 = n.number("vignetting_k2", -1.0, 1.0);
  s.black_level_dn = n.number("black_level_dn", 0.0, 255.0);
  return s;
}
}  // namespace

int bytes_per_pixel(PixelFormat format) {
  return format == PixelFormat::rgb8 ? 3 : 1;
}

Eigen::Matrix3d mount_rotation(double yaw_rad, double pitch_down_rad, double roll_rad) {
  // View frame: x along the view, y left, z up; yaw about z, then pitch down
  // (a positive rotation about y tips x towards -z), then roll about the view.
  const Eigen::Matrix3d R_body_view = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(pitch_down_rad, Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                                          .toRotationMatrix();
  // Optical axes in the view frame: x right = -y, y down = -z, z along = x.
  Eigen::Matrix3d R_view_optical;
  R_view_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R_body_view * R_view_optical;
}

CameraConfig load_camera_config(const std::filesystem::path& path, double scale) {
  const ParameterNode root = ParameterNode::load_file(path);
  const ParameterNode cam = root.child("camera");
  CameraConfig c;
  c.name = cam.text("name");
  c.camera_id = static_cast<std::uint16_t>(cam.integer("camera_id", 0, 65535));
  c.format = cam.choice("pixel_format", {"mono8", "rgb8"}) == "rgb8" ? PixelFormat::rgb8
                                                                     : PixelFormat::mono8;
  c.rate_hz = cam.number("rate_hz", 0.1, 1000.0);
  c.lens = load_lens(cam.child("lens"));
  if (scale != 1.0) c.lens = c.lens.scaled(scale);
  const ParameterNode mount = cam.child("mount");
  const auto p = mount.numbers("p_body_m", 3);
  c.mount.p_body_m = Eigen::Vector3d(p[0], p[1], p[2]);
  c.mount.R_body_camera = mount_rotation(mount.number("yaw_deg", -180, 180) * kDeg,
                                         mount.number("pitch_down_deg", -90, 90) * kDeg,
                                         mount.number("roll_deg", -180, 180) * kDeg);
  c.sensor = load_sensor(cam.child("sensor"));
  return c;
}

}  // namespace rig::render
