#include "rig/app/autonomy_process.hpp"

#include <fstream>

#include "rig/app/autonomy_config_writer.hpp"
#include "rig/app/mav_cameras.hpp"

namespace rig::app {

namespace fs = std::filesystem;

namespace {
// The picking role's first camera that has a stream: (its camera file's stem, URI).
std::optional<std::pair<std::string, std::string>> picking_stream(const fs::path& models_dir,
                                                                  const MavCameras& cameras) {
  const auto streams = cameras.streams();
  for (const RoleCamera& rc : cameras_of_role(models_dir, "picking"))
    for (const auto& [name, uri] : streams)
      if (name == rc.name) return std::make_pair(rc.camera_file.stem().string(), uri);
  return std::nullopt;
}
}  // namespace

void AutonomyLine::start(const AutonomyLaunch& launch, RadioNetwork& radio,
                         const FieldOrigin& origin) {
  const fs::path dir = launch.out_dir / "devices" / mav_.setup.id;
  const fs::path config = launch.out_dir / (mav_.setup.id + "-autonomy.yaml");
  AutonomyDevices devices{.fc_device = fs::absolute(dir / "fc"),
                          .fc_baud = mav_.devices.fc->baud_rate(),
                          .control_period_s = launch.control_period_s,
                          .feet_device = fs::absolute(dir / "feet"),
                          .cameras = {},
                          .synchronous_perception = launch.lockstep,
                          .downlink_port = radio.downlink_port(mav_.setup.id),
                          .mission_seed = launch.mission_seed,
                          .max_flight_time_s = launch.max_flight_time_s};
  devices.corrections_port = radio.corrections_port(mav_.setup.id);
  // A picking MAV's colour camera is not a landing-pattern camera: the treasure hunt
  // gets it as its picking camera (by its models/cameras file); other missions not at all.
  if (mav_.devices.cameras && mav_.setup.role != "picking")
    devices.cameras = mav_.devices.cameras->cameras().streams();
  if (mav_.devices.cameras && mav_.setup.role == "picking" && mav_.setup.mission == "treasure_hunt")
    devices.picking_camera = picking_stream(launch.models_dir, mav_.devices.cameras->cameras());
  if (mav_.devices.payload) devices.payload_bus = mav_.devices.payload->payload().host_address();
  std::ofstream(config) << autonomy_config_yaml(mav_.setup, fs::absolute(launch.models_dir),
                                                devices, origin);
  process_ = std::make_unique<supervisor::ChildProcess>(supervisor::ChildSpec{
      .name = "autonomy-" + mav_.setup.id,
      .argv = {launch.binary.string(), "--config", config.string(), "--verbose"},
      .log_path = launch.out_dir / "logs" / ("autonomy-" + mav_.setup.id + ".log")});
}

void AutonomyLine::request_stop() {
  if (process_ && !exit_) process_->request_stop();
}

void AutonomyLine::terminate(std::chrono::milliseconds grace) {
  if (process_ && !exit_) exit_ = process_->terminate(grace);
}

bool AutonomyLine::take_reply(std::int64_t t_ns) {
  return mav_.devices.fc->link().take_reply(t_ns);
}

void AutonomyLine::take_all(std::int64_t t_ns) {
  mav_.devices.fc->link().take_all(t_ns);
}

bool AutonomyLine::alive() {
  if (!process_) return false;
  if (!exit_) exit_ = process_->poll();
  return !exit_;
}

}  // namespace rig::app
