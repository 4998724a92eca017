#pragma once
// The emulated cameras of one MAV in a run: which cameras a role carries
// (models/cameras/roles.yaml), one rig::render::CameraDevice each on a Unix
// socket, and the exposure schedule on the simulated clock. The run session
// asks for the exposures due after every physics step, so each frame shows
// the world at its own exposure time and reaches the autonomy before the
// flight controller's broadcast that closes the period.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "firmware_bridge/camera/frame_server.hpp"
#include "rig/record/foxglove_view.hpp"
#include "rig/render/camera_device.hpp"

namespace rig::app {

//! One camera a role carries: the autonomy's name for it and the rig's camera file.
struct RoleCamera {
  std::string name;                   //!< the perception's camera name, e.g. "bottom"
  std::filesystem::path camera_file;  //!< models/cameras/<file>.yaml
};

//! The cameras of `role` from models/cameras/roles.yaml (none for a role not listed).
//! Throws firmware_bridge::params::ParameterError naming file and line.
std::vector<RoleCamera> cameras_of_role(const std::filesystem::path& models_dir,
                                        const std::string& role);

//! Counters of one camera for result.json.
struct CameraCounters {
  std::string name;
  std::uint64_t exposures = 0;
  std::uint64_t published = 0;
  std::uint64_t skipped_late = 0;  //!< exposures dropped because the rig ran late
  std::uint64_t disconnects = 0;   //!< times it fell off the bus (camera_disconnect)
  std::uint64_t frames_not_exposed_while_gone = 0;  //!< exposures due while off the bus
  firmware_bridge::camera::FrameServerStats stream;
};

class MavCameras {
 public:
  //! Opens a stream per camera at `socket_dir`/<name>.sock; `scale` scales the resolution;
  //! each camera's sensor noise is seeded by `seed_for(name)`.
  MavCameras(const std::vector<RoleCamera>& cameras, double scale,
             const render::GroundAppearance& ground, const std::filesystem::path& socket_dir,
             firmware_bridge::camera::DeliveryMode mode,
             const std::function<std::uint64_t(const std::string& camera)>& seed_for);

  //! True if some camera's exposure is due at or before `t_ns`.
  bool due(std::int64_t t_ns) const;
  //! Exposes and publishes every frame due at or before `t_ns`, stamped with its
  //! exposure time on the flight controller's clock (the run's time); `skip`
  //! drops the due exposures instead (a paced rig running late), counted.
  void capture_due(std::int64_t t_ns, const render::Scene& scene, const render::Pose& vehicle,
                   bool skip = false);
  //! Accepts readers and moves queued bytes (realtime delivery).
  void service();
  //! Takes camera `name` off the bus (its reader's connection closes, its exposures
  //! are not made) or plugs it back in; false if the MAV has no such camera.
  bool set_gone(const std::string& name, bool gone);
  //! The cameras' names, as the autonomy knows them.
  std::vector<std::string> names() const;
  //! Name and mounting pose of each camera (in order), for the recording's frames.
  std::vector<record::CameraView> views() const;
  //! Called with each camera's index, exposure time and image after it was published.
  using FrameObserver =
      std::function<void(std::size_t camera, std::int64_t t_ns, const render::Image& image)>;
  void set_frame_observer(FrameObserver observer) { observer_ = std::move(observer); }

  //! (name, stream URI) of each camera, for the autonomy's configuration.
  std::vector<std::pair<std::string, std::string>> streams() const;
  std::vector<CameraCounters> counters() const;

 private:
  struct Camera {
    std::string name;
    std::string uri;
    render::CameraMount mount;
    std::unique_ptr<render::CameraDevice> device;
    std::int64_t period_ns = 0;
    std::int64_t next_ns = 0;
    std::uint64_t exposures = 0;
    std::uint64_t published = 0;
    std::uint64_t skipped_late = 0;
    bool gone = false;
    std::uint64_t disconnects = 0;
    std::uint64_t not_exposed_while_gone = 0;
  };
  std::vector<Camera> cameras_;
  FrameObserver observer_;
};

}  // namespace rig::app
