// rig: the hardware-in-the-loop rig (world, devices, clock, scenarios, scoring).
//
//   rig run SCENARIO [--seed N] [--clock lockstep|realtime|scaled:N] [--out DIR] [--force]
//   rig serve SCENARIO [--out DIR]   (restarted on DIR: the same device paths and ports)
//   --live [ADDR] on run and serve: the run over the Foxglove WebSocket protocol (docs/live.md)
//   rig check SCENARIO [--models DIR]   validate only (what run and serve do first)
//   rig campaign run|status|report FILE|DIR ...   (docs/campaigns.md)
//
// Exit codes (run): 0 the judge says the goal was met (landed; completed for a
// survival judge), 1 mission failed,
// 2 configuration error. serve: 0 after SIGINT, 2 configuration error. check: 0 valid, 2 not.
// campaign: rig/campaign/campaign_command.hpp.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "firmware_bridge/program/program.hpp"
#include "rig/app/mav_cameras.hpp"
#include "rig/app/run_folder.hpp"
#include "rig/app/run_session.hpp"
#include "rig/campaign/campaign_command.hpp"
#include "rig/faults/fault_schedule.hpp"
#include "rig/live/live_server.hpp"
#include "rig/scenario/physical_checks.hpp"
#include "rig/vehicle/matrice100_params.hpp"
#include "rig/world/world_params.hpp"

namespace fs = std::filesystem;

namespace {

void on_signal(int) {
  rig::app::RunSession::request_stop();
}

void on_campaign_signal(int) {
  rig::campaign::CampaignCommand::stop_requested = 1;
  rig::campaign::RunFolder::stop_requested = 1;
}

// The rig lives in BUILD/bin; the sources (models, scripts) are found from the
// build's own record of them unless the user says otherwise.
fs::path self_dir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

// What a person reads at the end of a run: the outcome, the times, where the files are.
// camera_disconnect names a camera its MAV's role carries (models/cameras/roles.yaml);
// a MAV without cameras has no such device and the run reports the fault as unbound.
void check_camera_faults(const rig::scenario::Scenario& scenario,
                         const rig::faults::FaultSchedule& faults, const fs::path& models_dir) {
  for (const auto& v : scenario.vehicles) {
    std::vector<std::string> names;
    for (const auto& c : rig::app::cameras_of_role(models_dir, v.role)) names.push_back(c.name);
    if (!names.empty()) faults.check_cameras(v.id + "/cameras", names);
  }
}

void print_outcome(const rig::scenario::Scenario& scenario, const rig::app::RunResult& result,
                   const std::string& out_dir) {
  std::printf("\n%s (seed %llu, %s): %s\n  %s\n", scenario.name.c_str(),
              static_cast<unsigned long long>(scenario.seed), scenario.clock.to_string().c_str(),
              result.outcome.c_str(), result.detail.c_str());
  if (result.t_first_detection_s)
    std::printf("  first detection at %.2f s\n", *result.t_first_detection_s);
  if (result.t_touchdown_s) std::printf("  touchdown at %.2f s\n", *result.t_touchdown_s);
  if (result.t_landed_s)
    std::printf("  rotors off at %.2f s, %.2f m from the platform centre\n", *result.t_landed_s,
                result.touchdown_offset_m.value_or(NAN));
  std::printf(
      "  simulated %.1f s in %.1f s of wall time; max tilt %.1f deg; missed deadlines %lld\n",
      result.sim_time_s, result.wall_time_s, result.max_tilt_deg,
      static_cast<long long>(result.missed_deadlines));
  std::printf(
      "  result: %s/result.json\n  pictures: %s/top_view.png, %s/height_*.png\n  logs: "
      "%s/logs/\n",
      out_dir.c_str(), out_dir.c_str(), out_dir.c_str(), out_dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{
      "rig: hardware-in-the-loop rig for flying-robot autonomy. Simulates the world, emulates "
      "the devices on ptys and sockets, runs the autonomy against them and scores the run."};
  cli.require_subcommand(1);
  std::string scenario_file, clock_text, out_dir, models_dir = HILRIG_SOURCE_DIR "/models";
  std::string autonomy_binary = (self_dir() / "autonomy").string();
  std::string basestation_binary = (self_dir() / "basestation").string();
  std::string plot_script = HILRIG_SOURCE_DIR "/scripts/plot_run.py";
  std::optional<std::uint64_t> seed;

  auto* run =
      cli.add_subcommand("run", "run a scenario with one autonomy process per MAV and score it");
  run->add_option("scenario", scenario_file, "scenario YAML (models/scenarios/*.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("--seed", seed, "override the scenario's seed");
  run->add_option("--clock", clock_text,
                  "lockstep | realtime | scaled:N (default: the scenario's)");
  run->add_option("--out", out_dir, "run folder (default runs/<scenario>-<seed>)");
  run->add_option("--models", models_dir, "models/ folder")->check(CLI::ExistingDirectory);
  run->add_option("--autonomy", autonomy_binary, "the autonomy program")->check(CLI::ExistingFile);
  run->add_option("--basestation", basestation_binary,
                  "the basestation program (scenarios with basestation: true)")
      ->check(CLI::ExistingFile);
  run->add_option("--plot-script", plot_script, "picture script (empty: no pictures)");
  bool force = false;
  run->add_flag("--force", force,
                "replace the run already in the run folder (refused without: exit 2)");
  double camera_scale = 1.0;
  run->add_option("--camera-scale", camera_scale,
                  "camera resolution factor (1 = the camera files'; 0.5 for quick runs)")
      ->check(CLI::Range(0.05, 1.0));
  double record_cameras_hz = 0.0;
  const char* record_cameras_help =
      "record the camera images at this rate [Hz] into run.mcap as foxglove.CompressedImage "
      "(JPEG, quarter size: models/record/recorder.yaml); 0 = off";
  run->add_option("--record-cameras", record_cameras_hz, record_cameras_help)
      ->check(CLI::Range(0.0, 100.0));
  std::string live_text;
  const std::string live_help =
      "publish the recording's channels live over the Foxglove WebSocket protocol on ADDR "
      "(HOST:PORT, default " +
      std::string(rig::live::kDefaultLiveAddress) +
      ", loopback; port 0 picks a free one). The URL goes to RUN/live.json and stderr; in "
      "Foxglove: Open connection, Foxglove WebSocket, that URL (docs/live.md)";
  auto* live_on_run =
      run->add_option("--live", live_text, live_help)->expected(0, 1)->type_name("[ADDR]");
  double live_wait_s = 0.0;
  run->add_option("--live-wait", live_wait_s,
                  "with --live: wait up to this many seconds (wall) for a viewer to subscribe "
                  "before the clock starts, so it sees the run from its start")
      ->check(CLI::Range(0.0, 3600.0));

  auto* serve = cli.add_subcommand(
      "serve", "real time, no autonomy: expose the devices for an external onboard PC");
  serve->add_option("scenario", scenario_file, "scenario YAML")
      ->required()
      ->check(CLI::ExistingFile);
  serve->add_option("--out", out_dir, "run folder (default runs/<scenario>-serve)");
  serve->add_option("--models", models_dir, "models/ folder")->check(CLI::ExistingDirectory);
  serve->add_option("--camera-scale", camera_scale, "camera resolution factor")
      ->check(CLI::Range(0.05, 1.0));
  serve->add_option("--record-cameras", record_cameras_hz, record_cameras_help)
      ->check(CLI::Range(0.0, 100.0));
  auto* live_on_serve =
      serve->add_option("--live", live_text, live_help)->expected(0, 1)->type_name("[ADDR]");
  auto* check = cli.add_subcommand(
      "check", "validate a scenario and the models it names, start nothing (exit 0 or 2)");
  check->add_option("scenario", scenario_file, "scenario YAML")->required();
  check->add_option("--models", models_dir, "models/ folder")->check(CLI::ExistingDirectory);
  rig::campaign::CampaignCommand campaign(cli, {self_dir() / "rig", models_dir, autonomy_binary,
                                                HILRIG_SOURCE_DIR "/scripts/plot_campaign.py"});
  CLI11_PARSE(cli, argc, argv);
  if (campaign.parsed()) {
    firmware_bridge::program::install_stop_signals(on_campaign_signal);
    return campaign.run();
  }

  const bool serving = serve->parsed();
  rig::scenario::Scenario scenario;
  std::optional<rig::live::ListenAddress> live;
  try {
    scenario = rig::scenario::Scenario::load(scenario_file);
    // Kinds and parameters, and the cameras camera_disconnect names, before anything starts.
    const auto faults = rig::faults::FaultSchedule::load(scenario);
    check_camera_faults(scenario, faults, models_dir);
    rig::scenario::check_against_models(scenario, models_dir);       // starts inside the world
    (void)rig::vehicle::Matrice100Params::load_default(models_dir);  // the models ODE gets
    (void)rig::world::WorldParams::load_default(models_dir);
    if (seed) scenario.seed = *seed;
    if (!clock_text.empty()) scenario.clock = rig::clock::ClockMode::parse(clock_text);
    if (serving) scenario.clock = rig::clock::ClockMode::parse("realtime");
    if (live_on_run->count() > 0 || live_on_serve->count() > 0) {
      live = rig::live::parse_listen_address(live_text.empty() ? rig::live::kDefaultLiveAddress
                                                               : std::string_view(live_text));
    }
    if (live_wait_s > 0 && !live) throw std::invalid_argument("--live-wait needs --live");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rig: %s\n", e.what());
    return firmware_bridge::program::kExitBadConfiguration;
  }
  if (check->parsed()) {
    std::printf("%s: valid\n", scenario_file.c_str());
    return 0;
  }
  if (out_dir.empty()) {
    out_dir = "runs/" + scenario.name + "-" +
              (serving ? std::string("serve") : std::to_string(scenario.seed));
  }
  if (const auto why = rig::app::refuse_reuse(out_dir, force || serving)) {
    std::fprintf(stderr, "rig: %s\n", why->c_str());
    return firmware_bridge::program::kExitBadConfiguration;
  }
  rig::app::RunOptions options;
  options.models_dir = models_dir;
  options.out_dir = out_dir;
  options.autonomy_binary = autonomy_binary;
  options.basestation_binary = basestation_binary;
  options.plot_script = serving ? "" : plot_script;
  options.serve = serving;
  options.camera_scale = camera_scale;
  options.record_cameras_hz = record_cameras_hz;
  options.live = live;
  options.live_wait_s = live_wait_s;

  firmware_bridge::program::install_stop_signals(on_signal);
  return firmware_bridge::program::run_reporting_errors("rig", [&] {
    if (serving) {
      options.preferred_udp_ports = rig::app::keep_serve_session(out_dir);
    } else if (force) {
      rig::app::clear_previous_run(out_dir);
    }
    fs::create_directories(out_dir);
    rig::app::RunSession session(scenario, options);
    const auto result = session.run();
    if (serving) return 0;
    print_outcome(scenario, result, out_dir);
    return result.success ? 0 : 1;  // the judge says whether the goal was met
  });
}
