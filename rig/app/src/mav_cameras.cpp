#include "rig/app/mav_cameras.hpp"

#include <cmath>

#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/transport/uri.hpp"

namespace rig::app {

namespace fs = std::filesystem;
using firmware_bridge::params::ParameterNode;

namespace {

// sockaddr_un holds 108 bytes with the terminator.
constexpr std::size_t kMaxUnixPath = 107;

}  // namespace

std::vector<RoleCamera> cameras_of_role(const fs::path& models_dir, const std::string& role) {
  const auto root = ParameterNode::load_file(models_dir / "cameras" / "roles.yaml");
  std::vector<RoleCamera> out;
  if (!root.has(role)) return out;
  const auto list = root.child(role);
  if (!list.is_sequence()) root.fail(role, "a list of {name, file}");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const auto e = list.element(i);
    const fs::path file = models_dir / "cameras" / (e.text("file") + ".yaml");
    if (!fs::exists(file)) e.fail("file", "a camera in models/cameras/ (no " + file.string() + ")");
    out.push_back({e.text("name"), file});
  }
  return out;
}

MavCameras::MavCameras(const std::vector<RoleCamera>& cameras, double scale,
                       const render::GroundAppearance& ground, const fs::path& socket_dir,
                       firmware_bridge::camera::DeliveryMode mode,
                       const std::function<std::uint64_t(const std::string& camera)>& seed_for) {
  fs::create_directories(socket_dir);
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const auto config = render::load_camera_config(cameras[i].camera_file, scale);
    const fs::path socket = fs::absolute(socket_dir / (cameras[i].name + ".sock"));
    if (socket.string().size() > kMaxUnixPath) {
      throw std::runtime_error("camera socket path longer than a Unix socket allows (" +
                               std::to_string(kMaxUnixPath) + " bytes): " + socket.string() +
                               "; choose a shorter --out");
    }
    fs::remove(socket);  // a stale socket of an earlier run in the same folder
    Camera c;
    c.name = cameras[i].name;
    c.uri = "unix:" + socket.string();
    c.mount = config.mount;
    firmware_bridge::camera::FrameServerOptions options;
    options.mode = mode;
    c.device = std::make_unique<render::CameraDevice>(
        config, ground, firmware_bridge::transport::parse_device_uri(c.uri), options,
        seed_for(c.name));
    c.period_ns = std::llround(1e9 / config.rate_hz);
    cameras_.push_back(std::move(c));
  }
}

bool MavCameras::due(std::int64_t t_ns) const {
  for (const auto& c : cameras_) {
    if (c.next_ns <= t_ns) return true;
  }
  return false;
}

void MavCameras::capture_due(std::int64_t t_ns, const render::Scene& scene,
                             const render::Pose& vehicle, bool skip) {
  for (auto& c : cameras_) {
    while (c.next_ns <= t_ns) {
      if (c.gone) {
        ++c.not_exposed_while_gone;
        c.next_ns += c.period_ns;
        continue;
      }
      if (skip) {
        ++c.skipped_late;
        c.next_ns += c.period_ns;
        continue;
      }
      const auto r =
          c.device->capture(scene, vehicle, static_cast<std::uint64_t>(c.next_ns / 1000));
      ++c.exposures;
      if (r.published) ++c.published;
      if (r.published && observer_ && r.image) {
        observer_(static_cast<std::size_t>(&c - cameras_.data()), c.next_ns, *r.image);
      }
      c.next_ns += c.period_ns;
    }
  }
}

void MavCameras::service() {
  for (auto& c : cameras_) c.device->server().service();
}

std::vector<record::CameraView> MavCameras::views() const {
  std::vector<record::CameraView> out;
  for (const auto& c : cameras_) {
    out.push_back({.name = c.name,
                   .p_body_camera_m = c.mount.p_body_camera_m,
                   .q_body_camera = Eigen::Quaterniond(c.mount.R_body_camera).normalized()});
  }
  return out;
}

bool MavCameras::set_gone(const std::string& name, bool gone) {
  for (auto& c : cameras_) {
    if (c.name != name) continue;
    if (gone && !c.gone) {
      ++c.disconnects;
      c.device->unplug();
    } else if (!gone && c.gone) {
      c.device->plug_in();
    }
    c.gone = gone;
    return true;
  }
  return false;
}

std::vector<std::string> MavCameras::names() const {
  std::vector<std::string> out;
  for (const auto& c : cameras_) out.push_back(c.name);
  return out;
}

std::vector<std::pair<std::string, std::string>> MavCameras::streams() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& c : cameras_) out.emplace_back(c.name, "stream://" + c.uri);
  return out;
}

std::vector<CameraCounters> MavCameras::counters() const {
  std::vector<CameraCounters> out;
  for (const auto& c : cameras_)
    out.push_back({c.name, c.exposures, c.published, c.skipped_late, c.disconnects,
                   c.not_exposed_while_gone, c.device->server().stats()});
  return out;
}

}  // namespace rig::app
