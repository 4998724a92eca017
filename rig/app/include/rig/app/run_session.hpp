#pragma once
// One run of a scenario: the ODE world with its vehicles, the emulated devices
// on ptys, the autonomy processes, the clock, scoring and the run folder. The
// session wires the parts (docs/architecture.md): scenario_builder.hpp (world
// and devices), period_pump.hpp (the clock), judge.hpp (scoring),
// run_report.hpp (result.json, devices.json).
//
// Per control period (the autonomy's 20 ms): step the physics; at the
// boundary write every device's output up to t (foot switches first, the FC
// broadcast last); then, in lockstep, wait for each autonomy's reply for the
// period: its movement-control frame, or a request it waits on us to answer
// (bounded, counted as a missed deadline when it expires). In realtime and
// scaled modes the loop sleeps to follow the wall clock instead of waiting.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "rig/app/run_report.hpp"
#include "rig/clock/clock_mode.hpp"
#include "rig/live/live_server.hpp"
#include "rig/scenario/scenario.hpp"

namespace rig::app {

struct RunOptions {
  std::filesystem::path models_dir{};          //!< models/
  std::filesystem::path out_dir{};             //!< the run folder
  std::filesystem::path autonomy_binary{};     //!< the autonomy program
  std::filesystem::path basestation_binary{};  //!< the basestation program (`basestation: true`)
  std::filesystem::path plot_script{};         //!< scripts/plot_run.py (empty: no pictures)
  bool serve = false;                          //!< `rig serve`: no autonomy, run until SIGINT
  bool progress = true;                        //!< progress lines on stderr
  double camera_scale = 1.0;                   //!< camera resolution factor (1 = the camera files')
  double record_cameras_hz = 0.0;              //!< camera images into run.mcap [Hz] (0: none)
  //! --live: publish the recording's channels over the Foxglove WebSocket protocol here.
  std::optional<live::ListenAddress> live{};
  //! --live-wait: wait this long [s, wall] for a viewer to subscribe before the clock starts.
  double live_wait_s = 0.0;
  //! UDP ports to keep where free (run_folder.hpp: a restarted `rig serve`).
  std::map<std::string, std::uint16_t> preferred_udp_ports{};
};

class RunSession {
 public:
  RunSession(scenario::Scenario scenario, RunOptions options);
  ~RunSession();
  //! Runs to the end; writes result.json, the series and the pictures.
  RunResult run();
  //! Async-signal-safe: ends the run at the next period.
  static void request_stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rig::app
