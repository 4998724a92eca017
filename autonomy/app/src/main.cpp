// autonomy: the onboard program of a MAV (drivers, mission, MPC).
//
//   autonomy --config mav1.yaml [--fc /dev/ttyUSB0] [--downlink udp:127.0.0.1:14550]
//            [--corrections udp:127.0.0.1:14561]
//
// Exit codes: 0 mission finished or stopped by SIGINT/SIGTERM, 1 runtime
// failure, 2 bad configuration.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "autonomy/app/onboard_app.hpp"
#include "firmware_bridge/program/program.hpp"

namespace {
void on_signal(int) {
  autonomy::app::OnboardApp::request_stop();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "autonomy: the onboard program of a MAV. Opens the devices its configuration names, "
      "flies the mission, sends telemetry; the same binary runs on the aircraft and against the "
      "rig."};
  std::string config_file;
  std::string fc_device, downlink, corrections, models;
  cli.add_option("-c,--config", config_file,
                 "YAML configuration (devices, registration, field, mission)")
      ->required();
  cli.add_option("--fc", fc_device, "override flight_controller.device");
  cli.add_option("--downlink", downlink, "override downlink (udp:HOST:PORT)");
  cli.add_option("--corrections", corrections,
                 "override corrections (udp:HOST:PORT to listen on for the base station)");
  cli.add_option("--models", models, "override the models/ folder");
  bool verbose = false;
  cli.add_flag("-v,--verbose", verbose, "log the mission state and position once a second");
  CLI11_PARSE(cli, argc, argv);

  autonomy::app::AutonomyConfig config;
  try {
    config = autonomy::app::AutonomyConfig::load(config_file);
    if (!fc_device.empty()) config.fc_device = fc_device;
    if (!downlink.empty()) config.downlink = downlink;
    if (!corrections.empty()) config.corrections = corrections;
    if (!models.empty()) config.models_dir = models;
    config.verbose = verbose;
    config.validate();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "autonomy: bad configuration: %s\n", e.what());
    return firmware_bridge::program::kExitBadConfiguration;
  }

  firmware_bridge::program::install_stop_signals(on_signal);
  return firmware_bridge::program::run_reporting_errors("autonomy", [&] {
    autonomy::app::OnboardApp app(config);
    return app.run();
  });
}
