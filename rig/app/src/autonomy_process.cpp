#include "rig/app/autonomy_process.hpp"

#include <fstream>

#include "rig/app/autonomy_config_writer.hpp"

namespace rig::app {

namespace fs = std::filesystem;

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
                          .downlink_port = radio.downlink_port(mav_.setup.id)};
  devices.corrections_port = radio.corrections_port(mav_.setup.id);
  // A picking MAV's colour camera has no model in the autonomy's perception (no picking
  // mission yet): its stream stays in the device map but is not handed to the autonomy.
  if (mav_.devices.cameras && mav_.setup.role != "picking")
    devices.cameras = mav_.devices.cameras->cameras().streams();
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
