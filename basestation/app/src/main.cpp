// basestation: the base-station program (field frame and GNSS correction broadcast).
//
//   basestation --config base.yaml [--gnss /dev/ttyUSB0] [--corrections udp:192.168.1.255:14560]
//
// Reads the GNSS receiver on a serial port, compares its averaged fix with the
// surveyed antenna position and broadcasts the field frame and the offset at
// 1 Hz over UDP (docs/protocols/gnss-correction.md). Exit codes: 0 stopped by
// SIGINT/SIGTERM, 1 runtime failure, 2 bad configuration (file, line, key).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "basestation/app/station_app.hpp"
#include "firmware_bridge/program/program.hpp"

namespace {
void on_signal(int) {
  basestation::app::StationApp::request_stop();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "basestation: reads the base station's GNSS receiver, compares the averaged fix with the "
      "surveyed position and broadcasts the field frame and the correction offset at 1 Hz over "
      "UDP. The same binary runs in the field and against the rig."};
  std::string config_file, gnss_device, corrections, models;
  cli.add_option("-c,--config", config_file,
                 "YAML configuration (station, gnss, surveyed, field, corrections)")
      ->required();
  cli.add_option("--gnss", gnss_device, "override gnss.device");
  cli.add_option("--corrections", corrections, "override corrections (udp:HOST:PORT)");
  cli.add_option("--models", models, "override the models/ folder");
  bool verbose = false;
  cli.add_flag("-v,--verbose", verbose, "log the counters every status_log_period_s");
  CLI11_PARSE(cli, argc, argv);

  basestation::app::StationConfig config;
  try {
    config = basestation::app::StationConfig::load(config_file);
    if (!gnss_device.empty()) config.gnss_device = gnss_device;
    if (!corrections.empty()) config.corrections = corrections;
    if (!models.empty()) config.models_dir = models;
    config.verbose = verbose;
    config.validate();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "basestation: bad configuration: %s\n", e.what());
    return firmware_bridge::program::kExitBadConfiguration;
  }

  firmware_bridge::program::install_stop_signals(on_signal);
  return firmware_bridge::program::run_reporting_errors("basestation", [&] {
    basestation::app::StationApp app(config);
    return app.run();
  });
}
