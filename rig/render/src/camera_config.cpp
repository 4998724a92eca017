#include "rig/render/camera_config.hpp"

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::render {

using firmware_bridge::params::ParameterNode;

namespace {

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

CameraConfig load_camera_config(const std::filesystem::path& path, double scale) {
  const ParameterNode cam = ParameterNode::load_file(path).child("camera");
  CameraConfig c;
  static_cast<CameraDescription&>(c) =
      firmware_bridge::camera_model::load_camera_description(cam, scale);
  c.sensor = load_sensor(cam.child("sensor"));
  return c;
}

}  // namespace rig::render
