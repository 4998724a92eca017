// `rig run` end to end: the real rig and autonomy processes over real ptys.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "rig/supervisor/child_process.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using rig::supervisor::ChildProcess;
using ::testing::HasSubstr;

const fs::path kSource = HILRIG_TEST_SOURCE_DIR;
const fs::path kBinary = HILRIG_TEST_BINARY_DIR;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig-run-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Last row of a CSV for `body`, split by commas.
std::vector<std::string> last_row(const fs::path& csv, const std::string& body) {
  std::ifstream in(csv);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find("," + body + ",") != std::string::npos) last = line;
  }
  std::vector<std::string> fields;
  std::stringstream s(last);
  for (std::string f; std::getline(s, f, ',');) fields.push_back(f);
  return fields;
}

// The main job: the unmodified autonomy lands on the vehicle driving the figure
// eight at 15 km/h, seeing it only through the rendered cameras. Half
// resolution keeps CI quick (the detector's range shrinks with it; see
// tests/perception_on_render).
class LandingSeeds : public ::testing::TestWithParam<int> {};

TEST_P(LandingSeeds, LandsOnTheMovingVehicleInLockstep) {
  const int seed = GetParam();
  const fs::path out = fresh_dir("c1-" + std::to_string(seed));
  ChildProcess rig({.name = "rig",
                    .argv = {(kBinary / "bin/rig").string(), "run",
                             (kSource / "models/scenarios/c1_landing.yaml").string(), "--seed",
                             std::to_string(seed), "--camera-scale", "0.5", "--out", out.string()},
                    .log_path = out.string() + ".log"});
  const auto status = rig.wait_for(400s);
  ASSERT_TRUE(status) << "rig run did not finish; " << read_text(out.string() + ".log");
  const auto result = read_json(out / "result.json");
  EXPECT_EQ(status->code, 0) << read_text(out.string() + ".log");
  ASSERT_EQ(result["outcome"], "landed") << result.dump(2);
  EXPECT_EQ(result["seed"], seed);
  EXPECT_EQ(result["clock"], "lockstep");
  EXPECT_EQ(result["missed_deadlines"], 0);
  // The rig ends the run when the rotors are off; the autonomy may not have
  // seen the flight status change by then.
  EXPECT_THAT(result["vehicles"]["mav1"]["mission_state"].get<std::string>(),
              ::testing::AnyOf("touchdown", "done"));
  // Touchdown on the platform (1.5 m square), after the first detection, upright.
  EXPECT_LT(result["touchdown_offset_m"].get<double>(), 0.75);
  ASSERT_TRUE(result["t_first_detection_s"].is_number());
  ASSERT_TRUE(result["t_touchdown_s"].is_number()) << "feet on the platform before rotors off";
  EXPECT_LT(result["t_first_detection_s"].get<double>(), result["t_touchdown_s"].get<double>());
  EXPECT_LE(result["t_touchdown_s"].get<double>(), result["t_landed_s"].get<double>());
  EXPECT_LT(result["max_tilt_deg"].get<double>(), 36.0);  // the N1's tilt limit (35 deg) held
  // Every frame the cameras exposed reached the autonomy.
  for (const char* cam : {"bottom", "front"}) {
    const auto& c = result["vehicles"]["mav1"]["cameras"][cam];
    EXPECT_GT(c["published"].get<int>(), 400) << cam;  // 10 s at 40 Hz at least
    EXPECT_EQ(c["published"], c["exposures"]) << cam;
    EXPECT_EQ(c["lockstep_timeouts"], 0) << cam;
  }
  // The truth agrees: the MAV ends on the platform's top, riding along with it.
  const auto mav = last_row(out / "series/trajectories.csv", "mav1");
  const auto platform = last_row(out / "series/trajectories.csv", "landing_platform");
  ASSERT_GE(mav.size(), 6u);
  ASSERT_GE(platform.size(), 6u);
  EXPECT_LT(std::hypot(std::stod(mav[3]) - std::stod(platform[3]),
                       std::stod(mav[4]) - std::stod(platform[4])),
            0.75);
  EXPECT_GT(std::stod(mav[5]), std::stod(platform[5]));
  EXPECT_LT(std::stod(mav[5]), std::stod(platform[5]) + 0.5);
  // The pictures a person looks at, and the autonomy's clean stop.
  EXPECT_TRUE(fs::exists(out / "top_view.png"));
  EXPECT_TRUE(fs::exists(out / "height_mav1.png"));
  const std::string log = read_text(out / "logs/autonomy-mav1.log");
  EXPECT_THAT(log, HasSubstr("landing_decision"));
  EXPECT_THAT(log, HasSubstr("enter_touchdown"));
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(ThreeSeeds, LandingSeeds, ::testing::Values(1, 2, 3));

// Timing comes from data: with a 10 ms control period in the scenario the rig
// writes it into the autonomy's configuration, the autonomy steps once per
// period on the FC's clock (100 movement frames a second), and it still lands.
TEST(RigRun, ALandingWithA10MsControlPeriodStepsEveryPeriodAndLands) {
  const fs::path out = fresh_dir("c1-10ms");
  std::string text = read_text(kSource / "models/scenarios/c1_landing.yaml");
  const std::string from = "control_period_s: {value: 0.02,";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "control_period_s: {value: 0.01,");
  const fs::path scenario = out / "c1_landing_10ms.yaml";
  std::ofstream(scenario) << text;
  ChildProcess rig(
      {.name = "rig",
       .argv = {(kBinary / "bin/rig").string(), "run", scenario.string(), "--seed", "2",
                "--camera-scale", "0.5", "--out", (out / "run").string(), "--plot-script", ""},
       .log_path = out / "rig.log"});
  const auto status = rig.wait_for(400s);
  ASSERT_TRUE(status) << read_text(out / "rig.log");
  const auto result = read_json(out / "run/result.json");
  ASSERT_EQ(result["outcome"], "landed") << result.dump(2);
  EXPECT_EQ(result["missed_deadlines"], 0);
  EXPECT_THAT(read_text(out / "run/mav1-autonomy.yaml"), HasSubstr("control_period_s: 0.01\n"));
  // One movement frame per 10 ms period from the first step to the landing (and
  // through the shutdown, at most 3 s, that the counters include).
  const double sim_s = result["sim_time_s"].get<double>();
  const double frames = result["vehicles"]["mav1"]["fc_movement_accepted"].get<double>();
  EXPECT_GT(frames, 100.0 * (sim_s - 1.0)) << result.dump(2);
  EXPECT_LE(frames, 100.0 * (sim_s + 3.1)) << result.dump(2);
  fs::remove_all(out);
}

// Finds the autonomy started for `config` by its command line.
pid_t find_autonomy(const fs::path& config) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = read_text(entry.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find("--config " + config.string()) != std::string::npos) return std::stoi(name);
  }
  return -1;
}

TEST(RigRun, AnAutonomyKilledMidRunEndsTheRunAsCrashedWithEveryChildReaped) {
  const fs::path out = fresh_dir("kill");
  ChildProcess rig(
      {.name = "rig",
       .argv = {(kBinary / "bin/rig").string(), "run",
                (kSource / "models/scenarios/c1_landing.yaml").string(), "--out", out.string(),
                "--clock", "realtime", "--plot-script", "", "--camera-scale", "0.25"},
       .log_path = out.string() + ".log"});
  const fs::path config = out / "mav1-autonomy.yaml";
  pid_t autonomy = -1;
  for (int i = 0; i < 200 && autonomy < 0; ++i) {
    std::this_thread::sleep_for(25ms);
    autonomy = find_autonomy(config);
  }
  ASSERT_GT(autonomy, 0) << "the autonomy never started";
  std::this_thread::sleep_for(1500ms);  // in flight: past the handshake and the take-off request
  ASSERT_EQ(::kill(autonomy, SIGKILL), 0);
  const auto status = rig.wait_for(30s);
  ASSERT_TRUE(status) << "the rig did not end after its autonomy died";
  EXPECT_EQ(status->code, 1);
  const auto result = read_json(out / "result.json");
  EXPECT_EQ(result["outcome"], "crashed");
  EXPECT_THAT(result["detail"].get<std::string>(), HasSubstr("killed by SIGKILL"));
  EXPECT_EQ(find_autonomy(config), -1) << "an autonomy process outlived its run";
  fs::remove_all(out);
}

TEST(RigRun, ABadScenarioIsAConfigurationErrorNamingTheLine) {
  const fs::path out = fresh_dir("bad");
  const fs::path scenario = out / "bad.yaml";
  std::string text = read_text(kSource / "models/scenarios/c1_landing.yaml");
  text.replace(text.find("clock: lockstep"), 15, "clock: sideways");
  std::ofstream(scenario) << text;
  ChildProcess rig({.name = "rig",
                    .argv = {(kBinary / "bin/rig").string(), "run", scenario.string(), "--out",
                             (out / "run").string()},
                    .log_path = out / "rig.log"});
  const auto status = rig.wait_for(30s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 2);
  EXPECT_THAT(read_text(out / "rig.log"), HasSubstr("bad.yaml:"));
  EXPECT_THAT(read_text(out / "rig.log"),
              HasSubstr("clock: expected lockstep, realtime or scaled:N"));
  fs::remove_all(out);
}

TEST(RigRun, ABadFaultIsAConfigurationErrorNamingTheLineAndTheValidKinds) {
  const fs::path out = fresh_dir("badfault");
  const fs::path scenario = out / "badfault.yaml";
  std::string text = read_text(kSource / "models/scenarios/c1_landing_faults.yaml");
  const std::string kind = "kind: serial_latency";
  text.replace(text.find(kind), kind.size(), "kind: serial_hiccup");
  std::ofstream(scenario) << text;
  ChildProcess rig({.name = "rig",
                    .argv = {(kBinary / "bin/rig").string(), "run", scenario.string(), "--out",
                             (out / "run").string()},
                    .log_path = out / "rig.log"});
  const auto status = rig.wait_for(30s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 2);
  const std::string log = read_text(out / "rig.log");
  EXPECT_THAT(log, HasSubstr("badfault.yaml:"));
  EXPECT_THAT(log, HasSubstr("faults[3].kind: expected one of the fault kinds gnss_drift_scale"));
  EXPECT_THAT(log, HasSubstr("camera_disconnect, got 'serial_hiccup'"));
  EXPECT_FALSE(fs::exists(out / "run")) << "nothing may start before the schedule is valid";
  fs::remove_all(out);
}

// camera_disconnect names a camera of the MAV's role (models/cameras/roles.yaml): the
// landing MAV carries bottom and front, so "rear" ends `rig run` with exit 2 and the line.
TEST(RigRun, ACameraFaultOnACameraTheMavDoesNotCarryIsAConfigurationError) {
  const fs::path out = fresh_dir("badcamera");
  const fs::path scenario = out / "badcamera.yaml";
  std::string text = read_text(kSource / "models/scenarios/field_camera_disconnect.yaml");
  const std::string camera = "camera: bottom";
  ASSERT_NE(text.find(camera), std::string::npos);
  text.replace(text.find(camera), camera.size(), "camera: rear");
  std::ofstream(scenario) << text;
  ChildProcess rig({.name = "rig",
                    .argv = {(kBinary / "bin/rig").string(), "run", scenario.string(), "--out",
                             (out / "run").string()},
                    .log_path = out / "rig.log"});
  const auto status = rig.wait_for(30s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->code, 2);
  const std::string log = read_text(out / "rig.log");
  EXPECT_THAT(log, HasSubstr("badcamera.yaml:"));
  EXPECT_THAT(log, HasSubstr(".camera: expected a camera of mav1: bottom, front, got 'rear'"));
  EXPECT_FALSE(fs::exists(out / "run")) << "nothing may start before the schedule is valid";
  fs::remove_all(out);
}

TEST(RigRun, FaultScenarioRunsWithRealisticSensorsAndListsItsFaultEvents) {
  const fs::path out = fresh_dir("c1faults");
  const fs::path scenario = out / "c1_landing_faults_25s.yaml";
  std::string text = read_text(kSource / "models/scenarios/c1_landing_faults.yaml");
  const std::string limit = "time_limit_s: {value: 60";
  text.replace(text.find(limit), limit.size(), "time_limit_s: {value: 25");
  std::ofstream(scenario) << text;
  ChildProcess rig({.name = "rig",
                    .argv = {(kBinary / "bin/rig").string(), "run", scenario.string(), "--out",
                             (out / "run").string(), "--camera-scale", "0.25"},
                    .log_path = out / "rig.log"});
  const auto status = rig.wait_for(240s);
  ASSERT_TRUE(status) << "rig run did not finish; " << read_text(out / "rig.log");
  EXPECT_EQ(status->code, 1) << read_text(out / "rig.log");
  const auto result = read_json(out / "run/result.json");
  EXPECT_EQ(result["outcome"], "timeout") << result.dump(2);
  std::map<std::string, double> starts;
  for (const auto& e : result["fault_events"]) {
    if (e["phase"] == "start") starts[e["kind"].get<std::string>()] = e["t_s"].get<double>();
  }
  ASSERT_TRUE(starts.contains("baro_drift_ramp")) << result["fault_events"].dump(2);
  EXPECT_NEAR(starts["baro_drift_ramp"], 5.0, 0.0011);
  ASSERT_TRUE(starts.contains("serial_byte_loss"));
  EXPECT_NEAR(starts["serial_byte_loss"], 20.0, 0.0011);
  // The condition faults start on the way up to the 8 m search height.
  ASSERT_TRUE(starts.contains("foot_switch_stuck"));
  ASSERT_TRUE(starts.contains("gnss_jump"));
  EXPECT_LT(starts["foot_switch_stuck"], starts["gnss_jump"]);
  EXPECT_FALSE(starts.contains("wind_gust"));      // at 30 s, after this run's end
  EXPECT_FALSE(result["t_landed_s"].is_number());  // one stuck switch is no touchdown
  // Realistic sensors: the broadcast height (the N1's barometric estimate) is not the truth.
  const auto height = last_row(out / "run/series/heights.csv", "mav1");
  ASSERT_GE(height.size(), 4u);
  EXPECT_GT(std::abs(std::stod(height[3]) - std::stod(height[2])), 1e-3);
  EXPECT_THAT(read_text(out / "rig.log"), HasSubstr("fault gnss_jump start on mav1/gnss"));
  fs::remove_all(out);
}

// The base station in a run: its emulated receiver on a pty at the surveyed
// antenna with the arena's atmospheric error, the basestation program as a
// child, its corrections through the radio relay (50 ms latency) to the
// autonomy, which applies them; the downlink reaches the rig through the relay.
TEST(RigRun, BasestationCorrectionsReachTheAutonomyThroughTheRelay) {
  const fs::path out = fresh_dir("c1base");
  const fs::path scenario = out / "c1_landing_basestation_12s.yaml";
  std::string text = read_text(kSource / "models/scenarios/c1_landing_basestation.yaml");
  const std::string limit = "time_limit_s: {value: 60";
  text.replace(text.find(limit), limit.size(), "time_limit_s: {value: 12");
  std::ofstream(scenario) << text;
  ChildProcess rig({.name = "rig",
                    .argv = {(kBinary / "bin/rig").string(), "run", scenario.string(), "--out",
                             (out / "run").string(), "--camera-scale", "0.25", "--plot-script", ""},
                    .log_path = out / "rig.log"});
  const auto status = rig.wait_for(240s);
  ASSERT_TRUE(status) << "rig run did not finish; " << read_text(out / "rig.log");
  EXPECT_EQ(status->code, 1) << read_text(out / "rig.log");  // 12 s: no landing yet
  const auto result = read_json(out / "run/result.json");
  EXPECT_EQ(result["outcome"], "timeout") << result.dump(2);
  EXPECT_EQ(result["missed_deadlines"], 0);
  const auto& radio = result["radio"];
  // 12 s of GNSS time at 5 Hz from t = 0, one broadcast per second from the first epoch.
  EXPECT_NEAR(radio["basestation"]["gnss_epochs"].get<int>(), 60.5, 0.5) << radio.dump(2);
  EXPECT_NEAR(radio["basestation"]["broadcasts_expected"].get<int>(), 12.5, 0.5);
  EXPECT_GE(radio["basestation"]["broadcasts_waited"], 12);
  EXPECT_EQ(radio["basestation"]["broadcasts_missed"], 0);
  std::map<std::string, nlohmann::json> links;
  for (const auto& l : radio["links"])
    links[l["from"].get<std::string>() + ">" + l["to"].get<std::string>()] = l;
  ASSERT_TRUE(links.contains("basestation>mav1")) << radio.dump(2);
  ASSERT_TRUE(links.contains("mav1>ground"));
  const auto& corrections = links["basestation>mav1"];
  EXPECT_GE(corrections["sent"].get<int>(), 12);
  EXPECT_EQ(corrections["sent"].get<int>(),
            corrections["delivered"].get<int>() + corrections["lost"].get<int>());
  EXPECT_EQ(corrections["send_failures"], 0);
  EXPECT_GT(links["mav1>ground"]["delivered"].get<int>(), 40);  // 5 Hz downlink
  const std::string autonomy_log = read_text(out / "run/logs/autonomy-mav1.log");
  EXPECT_THAT(autonomy_log, HasSubstr("GNSS corrections from the base station start"));
  const std::string station_log = read_text(out / "run/logs/basestation.log");
  EXPECT_THAT(station_log, HasSubstr("status surveying -> correcting"));
  EXPECT_THAT(station_log, HasSubstr("stopping;"));  // stopped by the rig, cleanly
  EXPECT_THAT(read_text(out / "run/basestation.yaml"), HasSubstr("corrections: udp:127.0.0.1:"));
  fs::remove_all(out);
}

TEST(RigServe, ExposesTheDevicesForAnExternalDriver) {
  const fs::path out = fresh_dir("serve");
  ChildProcess rig({.name = "rig serve",
                    .argv = {(kBinary / "bin/rig").string(), "serve",
                             (kSource / "models/scenarios/fc_validation.yaml").string(), "--out",
                             (out / "run").string()},
                    .log_path = out / "serve.log"});
  const fs::path map_file = out / "run/devices.json";
  // 10 s: a sanitized rig on a loaded machine takes more than 5 s to open its devices.
  for (int i = 0; i < 400 && !fs::exists(map_file); ++i) std::this_thread::sleep_for(25ms);
  ASSERT_TRUE(fs::exists(map_file)) << read_text(out / "serve.log");
  const auto map = read_json(map_file);
  // The same map is printed as one JSON line on stdout.
  EXPECT_THAT(read_text(out / "serve.log"), HasSubstr(R"("scenario":"fc_validation")"));
  const std::string fc = map["vehicles"][0]["flight_controller"];
  EXPECT_TRUE(fs::is_symlink(fc));
  // An onboard program configured with nothing but the printed paths flies against it.
  const fs::path config = out / "external.yaml";
  std::ofstream(config)
      << "vehicle: mav1\nmodels: " << (kSource / "models").string() << "\n"
      << "flight_controller: {device: " << fc
      << ", baud: 230400, app_id: " << map["vehicles"][0]["app_id"].get<int>()
      << ", app_key: 8bd0c6d1e4bde9be7d0bd3d85a3bbaf2b71ae27f71ea9f0c3a10a4ec7e8f6c35}\n"
      << "foot_switches: {device: " << map["vehicles"][0]["foot_switches"].get<std::string>()
      << "}\n"
      << "field: {latitude_deg: 24.4539, longitude_deg: 54.3773, height_m: 5, x_bearing_deg: 90}\n"
      << "mission: landing\n";
  ChildProcess autonomy({.name = "autonomy",
                         .argv = {(kBinary / "bin/autonomy").string(), "--config", config.string()},
                         .log_path = out / "autonomy.log"});
  std::this_thread::sleep_for(4s);  // real time: handshake, control, take-off
  autonomy.request_stop();
  const auto stopped = autonomy.wait_for(5s);
  ASSERT_TRUE(stopped);
  EXPECT_TRUE(stopped->exited && stopped->code == 0) << stopped->describe();
  const std::string log = read_text(out / "autonomy.log");
  EXPECT_THAT(log, HasSubstr("connected to M100 firmware 3.1.10.0"));
  EXPECT_THAT(log, HasSubstr("enter_take_off"));
  EXPECT_THAT(log, HasSubstr("released control authority"));
  rig.request_stop();  // SIGTERM ends serve cleanly
  const auto rig_status = rig.wait_for(5s);
  ASSERT_TRUE(rig_status);
  EXPECT_EQ(rig_status->code, 0) << rig_status->describe();
  fs::remove_all(out);
}

TEST(RigRun, EveryProgramExplainsItself) {
  for (const char* program : {"rig", "autonomy", "basestation", "plan-trajectory"}) {
    const fs::path log = fresh_dir(std::string("help-") + program) / "help.txt";
    ChildProcess p({.name = program,
                    .argv = {(kBinary / "bin" / program).string(), "--help"},
                    .log_path = log});
    const auto status = p.wait_for(10s);
    ASSERT_TRUE(status);
    EXPECT_EQ(status->code, 0) << program;
    EXPECT_THAT(read_text(log), HasSubstr("Usage")) << program;
  }
}

}  // namespace
