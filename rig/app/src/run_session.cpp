#include "rig/app/run_session.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "firmware_bridge/field_frame/field_frame.hpp"
#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/telemetry/downlink.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"
#include "firmware_bridge/transport/virtual_serial_device.hpp"
#include "rig/aircraft/fc_vehicle_adapter.hpp"
#include "rig/app/autonomy_config_writer.hpp"
#include "rig/app/mav_cameras.hpp"
#include "rig/app/mav_payload.hpp"
#include "rig/app/radio_network.hpp"
#include "rig/clock/lockstep_barrier.hpp"
#include "rig/devices/flight_controller_emulator.hpp"
#include "rig/devices/foot_switch_emulator.hpp"
#include "rig/faults/fault_injector.hpp"
#include "rig/record/run_recording.hpp"
#include "rig/record/run_series.hpp"
#include "rig/render/scene.hpp"
#include "rig/supervisor/child_process.hpp"
#include "rig/vehicle/matrice100.hpp"
#include "rig/world/disks.hpp"
#include "rig/world/landing_vehicle.hpp"
#include "rig/world/world.hpp"

namespace rig::app {

namespace fs = std::filesystem;
namespace transport = firmware_bridge::transport;
using firmware_bridge::params::ParameterNode;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

std::atomic<bool> g_stop{false};

transport::ShaperClock::time_point sim_time_point(std::int64_t t_ns) {
  return transport::ShaperClock::time_point(std::chrono::nanoseconds(t_ns));
}

devices::RcMode rc_mode(scenario::RcSwitch s) {
  switch (s) {
    case scenario::RcSwitch::p:
      return devices::RcMode::p;
    case scenario::RcSwitch::a:
      return devices::RcMode::a;
    case scenario::RcSwitch::f:
      return devices::RcMode::f;
  }
  return devices::RcMode::f;
}

double tilt_deg(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d up = q * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(up.z(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

// A loopback port nobody uses now, for the payload node's CAN-over-UDP hub.
std::uint16_t free_loopback_udp_port() {
  return transport::UdpEndpoint(transport::UdpAddress{"127.0.0.1", 0}).local_address().port;
}

FieldOrigin field_origin(const ParameterNode& arena) {
  const auto g = arena.child("geodetic");
  return {g.number("origin_latitude_deg"), g.number("origin_longitude_deg"),
          g.number("origin_height_m"), g.number("x_bearing_deg")};
}

}  // namespace

// One MAV: its body, its N1 on a pty, its foot switches on a pty, its autonomy.
struct MavSlot {
  scenario::VehicleSetup setup;
  std::unique_ptr<vehicle::Matrice100> body;
  std::unique_ptr<aircraft::FcVehicleAdapter> adapter;
  std::unique_ptr<devices::FlightControllerEmulator> fc;
  std::unique_ptr<transport::VirtualSerialDevice> fc_link;
  std::unique_ptr<sensors::ContactSwitchBank> foot_switches;  // contacts -> switch outputs
  std::unique_ptr<devices::FootSwitchEmulator> feet;
  std::unique_ptr<transport::VirtualSerialDevice> feet_link;
  std::unique_ptr<MavCameras> cameras;  // none for a role without cameras
  std::unique_ptr<MavPayload> payload;  // role picking: gripper, LIDAR, payload node on CAN
  std::unique_ptr<supervisor::ChildProcess> autonomy;
  int participant = -1;
  std::deque<std::uint8_t> fc_inbox;  // read from the FC line, not yet given to the emulator
  bool streaming = false;             // past its first request: one movement frame ends each period
  std::string mission_state = "-";
  // The autonomy's own height once it corrects the barometer visually (downlink), else NaN.
  double corrected_height_m = std::nan("");
  std::optional<double> t_first_detection_s;
  std::optional<double> t_touchdown_s;
  bool ever_airborne = false;
  double max_tilt_deg = 0;
  std::optional<supervisor::ExitStatus> exit;
  double rest_z_m = 0;  // body height when standing on the ground
};

struct RunSession::Impl {
  scenario::Scenario scenario;
  RunOptions options;
  FieldOrigin origin;
  firmware_bridge::field_frame::FieldFrame field;
  world::ArenaParams arena;
  std::unique_ptr<world::World> world;
  std::unique_ptr<world::LandingVehicle> landing_vehicle;
  std::unique_ptr<world::Disks> disks;  // the scenario's disk field, if it names one
  std::vector<std::unique_ptr<MavSlot>> mavs;
  std::unique_ptr<RadioNetwork> radio;  // relay, ground station, base station
  clock::LockstepBarrier barrier;
  std::unique_ptr<record::RunSeriesWriter> series;
  std::unique_ptr<render::GroundAppearance> ground;  // loaded once if any MAV has cameras
  render::LandingPattern pattern;
  std::unique_ptr<record::RunRecording> recording;            // RUN/run.mcap
  std::unique_ptr<sensors::GnssAtmosphericError> atmosphere;  // sensors: realistic
  std::unique_ptr<faults::FaultInjector> fault_injector;
  std::vector<faults::VehicleHeight> heights;  // the truth the fault conditions read
  std::int64_t step_ns = 1'000'000;
  int steps_per_period = 20;

  Impl(scenario::Scenario s, RunOptions o, FieldOrigin fo, world::ArenaParams a)
      : scenario(std::move(s)),
        options(std::move(o)),
        origin(fo),
        field({fo.latitude_deg, fo.longitude_deg, fo.height_m},
              fo.x_bearing_deg * std::numbers::pi / 180.0),
        arena(std::move(a)) {}

  std::int64_t now_ns() const { return world->steps() * step_ns; }
  void build_world();
  void start_devices(MavSlot& m);
  // Lockstep: the autonomy sees a line's bytes only at the period boundary, foot
  // switches before the broadcast; written as they cross, the broadcast that
  // closes a period reached it mid-period and its step raced the foot switches.
  bool lockstep_lines() const { return scenario.clock.kind == clock::ClockKind::kLockstep; }
  void start_autonomy(MavSlot& m);
  void step_physics();
  void capture_frames(std::int64_t t_ns);
  bool late = false;  // paced clock: the rig runs behind the wall clock
  render::Scene scene_at(double t_s) const;
  void write_outputs(std::int64_t t_ns);
  std::uint64_t replies(const MavSlot& m) const;
  bool pump_inputs(MavSlot& m, std::int64_t t_ns, bool one_reply = false);
  void answer_now(MavSlot& m, std::int64_t t_ns);
  bool wait_for_replies(std::int64_t period, std::chrono::nanoseconds timeout);
  void read_downlink();
  void record_series(double t_s);
  std::optional<RunResult> judge(double t_s);
  bool on_platform(const MavSlot& m, double t_s) const;
  void write_result(const RunResult& r) const;
  void progress(double t_s, double wall_s) const;
  void write_device_map() const;
  void stop_autonomies();
  void start_faults();
};

// The autonomy releases control authority when asked to stop; the world keeps
// running (and its devices answering) until it has, for a few seconds at most.
void RunSession::Impl::stop_autonomies() {
  for (auto& m : mavs) {
    if (m->autonomy && !m->exit) m->autonomy->request_stop();
  }
  const auto give_up = Clock::now() + 3s;
  auto running = [&] {
    bool any = false;
    for (auto& m : mavs) {
      if (m->autonomy && !m->exit) any = !(m->exit = m->autonomy->poll()) || any;
    }
    return any;
  };
  while (running() && Clock::now() < give_up) {
    for (int i = 0; i < steps_per_period; ++i) step_physics();
    write_outputs(now_ns());
    for (auto& m : mavs) pump_inputs(*m, now_ns());
    std::this_thread::sleep_for(2ms);
  }
  for (auto& m : mavs) {
    if (m->autonomy && !m->exit) m->exit = m->autonomy->terminate(1s);
  }
  radio->stop_basestation(1s);
}

void RunSession::request_stop() {
  g_stop = true;
}

RunSession::RunSession(scenario::Scenario scenario, RunOptions options) {
  const auto arena_root =
      ParameterNode::load_file(options.models_dir / "arenas" / (scenario.arena + ".yaml"));
  auto arena = world::ArenaParams::load(arena_root);
  const FieldOrigin origin = field_origin(arena_root);
  impl_ = std::make_unique<Impl>(std::move(scenario), std::move(options), origin, std::move(arena));
  impl_->build_world();
}

RunSession::~RunSession() = default;

void RunSession::Impl::build_world() {
  const auto physics = world::WorldParams::load_default(options.models_dir.string());
  step_ns = std::llround(physics.step_s * 1e9);
  steps_per_period = static_cast<int>(std::lround(scenario.control_period_s / physics.step_s));
  auto params = physics;
  params.wind.steady_world_m_s = scenario.wind.steady_world_m_s;
  if (scenario.wind.gust_std_m_s > 0) {
    params.wind.gust_std_horizontal_m_s = scenario.wind.gust_std_m_s;
    params.wind.gust_correlation_time_s = scenario.wind.gust_correlation_time_s;
  }
  world = std::make_unique<world::World>(params, scenario.seed);
  world::apply_arena_ground(*world, arena);
  if (scenario.landing_vehicle.enabled) {
    landing_vehicle = std::make_unique<world::LandingVehicle>(*world, arena.landing_vehicle,
                                                              scenario.landing_vehicle.start_s_m);
  }
  if (!scenario.disks.empty()) {
    disks = std::make_unique<world::Disks>(
        *world, world::DiskFieldParams::load_named(options.models_dir.string(), scenario.disks));
  }
  const auto mav_params = vehicle::Matrice100Params::load_default(options.models_dir.string());
  std::optional<sensors::NavigationSensorParams> nav_params;
  if (scenario.sensors == scenario::SensorMode::realistic) {
    nav_params = sensors::NavigationSensorParams::load(options.models_dir / "sensors");
    atmosphere = std::make_unique<sensors::GnssAtmosphericError>(nav_params->atmosphere,
                                                                 world->derive_seed(0x61746d6fULL));
  }
  // The N1's magnetometer runs in both sensor modes: its disturbance flag drives the
  // compass failsafe. Ideal sensors: no noise and no residual hard iron.
  auto mag_params = sensors::MagnetometerParams::load(
      ParameterNode::load_file(options.models_dir / "sensors/magnetometer.yaml"));
  if (scenario.sensors == scenario::SensorMode::ideal) {
    mag_params.noise_density_gauss_sqrt_hz = 0.0;
    mag_params.hard_iron_sigma_gauss = 0.0;
  }
  fs::create_directories(options.out_dir / "logs");
  const RadioNetworkSetup radio_setup{.models_dir = options.models_dir,
                                      .out_dir = options.out_dir,
                                      .arena = scenario.arena,
                                      .seed = world->derive_seed(0x726164696fULL),
                                      .period_ns = steps_per_period * step_ns,
                                      .radio_override = scenario.radio,
                                      .basestation = scenario.basestation,
                                      .atmosphere = atmosphere.get()};
  radio = std::make_unique<RadioNetwork>(radio_setup, field);
  for (const auto& setup : scenario.vehicles) {
    auto m = std::make_unique<MavSlot>();
    m->setup = setup;
    // Start resting on the feet: the body origin sits above the ground by the feet's depth.
    double feet_depth_m = 0;
    for (std::size_t i = 0; i < mav_params.feet.positions_body_m.size(); ++i) {
      feet_depth_m = std::max(feet_depth_m, -mav_params.feet.positions_body_m[i].z() +
                                                mav_params.feet.pad_box_m.z() / 2);
    }
    const Eigen::Vector3d start = setup.start_p_world_m + Eigen::Vector3d(0, 0, feet_depth_m);
    m->body = std::make_unique<vehicle::Matrice100>(*world, mav_params, setup.id, start,
                                                    setup.start_yaw_rad);
    m->rest_z_m = feet_depth_m;
    m->adapter = std::make_unique<aircraft::FcVehicleAdapter>(*m->body, field, 0.0);
    m->adapter->set_rc_mode(rc_mode(setup.flight_controller.rc_mode));
    if (nav_params) {
      m->adapter->use_realistic_sensors(
          *nav_params, *atmosphere,
          world->derive_seed(std::hash<std::string>{}(setup.id + "/nav")));
    }
    m->adapter->use_magnetometer(mag_params,
                                 world->derive_seed(std::hash<std::string>{}(setup.id + "/mag")));
    if (setup.role == "picking") {
      const std::string bus = setup.payload_bus.empty()
                                  ? "udp-hub:127.0.0.1:" + std::to_string(free_loopback_udp_port())
                                  : setup.payload_bus;
      m->payload = std::make_unique<MavPayload>(
          *world, m->body->ode_body(),
          MavPayloadSetup{
              .models_dir = options.models_dir,
              .id = setup.id,
              .bus_address = bus,
              .body_height_m = feet_depth_m,
              .switch_bounce = scenario.sensors == scenario::SensorMode::realistic,
              .seed = world->derive_seed(std::hash<std::string>{}(setup.id + "/payload"))});
    }
    m->participant = barrier.add_participant(setup.id);
    radio->add_mav(setup.id);
    start_devices(*m);
    mavs.push_back(std::move(m));
  }
  std::vector<std::string> ids;
  for (const auto& m : mavs) ids.push_back(m->setup.id);
  recording = std::make_unique<record::RunRecording>(
      options.out_dir / record::kRunRecordingFile,
      record::load_run_recording_options(options.models_dir), ids, landing_vehicle != nullptr);
  for (auto& m : mavs) m->fc->set_observer(recording->fc_observer(m->setup.id));
  series = std::make_unique<record::RunSeriesWriter>(options.out_dir);
  const double hx = arena.length_x_m / 2, hy = arena.width_y_m / 2;
  series->shape("arena", {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}}, true);
  if (landing_vehicle) {
    std::vector<std::pair<double, double>> track;
    const double length = landing_vehicle->track().length_m();
    for (int i = 0; i <= 400; ++i) {
      const auto pose = landing_vehicle->track().pose_at(length * i / 400.0);
      track.emplace_back(pose.p_world_m.x(), pose.p_world_m.y());
    }
    series->shape("track", track, true);
  }
  start_faults();
}

// The fault schedule (docs/faults.md) on this run's devices, sensors, vehicles and wind.
void RunSession::Impl::start_faults() {
  fault_injector = std::make_unique<faults::FaultInjector>(faults::FaultSchedule::load(scenario));
  fault_injector->add_wind(world->wind());
  std::vector<std::string> radio_mavs;
  for (const auto& m : mavs) radio_mavs.push_back(m->setup.id);
  fault_injector->add_radio(radio->relay(), radio_mavs,
                            radio->has_basestation() ? kBasestationNode : "");
  if (atmosphere) fault_injector->add_gnss_atmosphere(*atmosphere);
  for (auto& m : mavs) {
    auto* nav = m->adapter->navigation();
    fault_injector->add_mav({.id = m->setup.id,
                             .body = m->body.get(),
                             .magnetometer = m->adapter->magnetometer(),
                             .fc_link = m->fc_link.get(),
                             .feet_link = m->feet_link.get(),
                             .foot_switches = m->foot_switches.get(),
                             .gnss = nav ? &nav->receiver() : nullptr,
                             .baro = nav ? &nav->barometer() : nullptr});
    if (m->payload) {
      MavPayload& p = *m->payload;
      fault_injector->add_lidar(m->setup.id + "/lidar", p.lidar().model());
      fault_injector->add_switches(m->setup.id + "/gripper", p.rod_switch(), 1);
      fault_injector->add_gripper(m->setup.id + "/gripper", p.gripper());
      fault_injector->add_payload_node(m->setup.id + "/payload", p.node());
    }
    heights.push_back({m->setup.id, 0.0});
  }
  for (const auto* f : fault_injector->unbound()) {
    std::fprintf(stderr,
                 "[rig] %s: fault %s on %s: that device is not emulated in rig run yet; "
                 "ignored\n",
                 f->where.c_str(), std::string(faults::to_string(f->kind)).c_str(),
                 f->device.c_str());
  }
  fault_injector->schedule().add_event_listener([](const faults::FaultEvent& e) {
    std::fprintf(stderr, "[rig] t=%.3f s fault %s %s on %s\n", e.t_s,
                 std::string(faults::to_string(e.kind)).c_str(),
                 std::string(faults::to_string(e.phase)).c_str(), e.device.c_str());
  });
  fault_injector->schedule().add_event_listener([this](const faults::FaultEvent& e) {
    recording->fault_event(std::llround(e.t_s * 1e9), e.device, faults::to_string(e.kind),
                           faults::to_string(e.phase));
  });
}

void RunSession::Impl::start_devices(MavSlot& m) {
  const fs::path dir = options.out_dir / "devices" / m.setup.id;
  const auto fc_params = devices::FlightControllerParams::load_file(
      options.models_dir / "devices/flight_controller.yaml");
  devices::FlightControllerScenario fc_scenario;
  fc_scenario.app_id = m.setup.flight_controller.app_id;
  fc_scenario.app_key_hex = m.setup.flight_controller.app_key_hex;
  m.fc = std::make_unique<devices::FlightControllerEmulator>(fc_params, fc_scenario, *m.adapter, 0);
  const std::uint64_t seed = world->derive_seed(std::hash<std::string>{}(m.setup.id));
  m.fc_link = std::make_unique<transport::VirtualSerialDevice>(
      transport::VirtualSerialConfig{.link_path = dir / "fc",
                                     .baud_rate = static_cast<std::uint32_t>(fc_params.baud_rate),
                                     .throttle = true,
                                     .seed = seed,
                                     .write_on_send = !lockstep_lines()});
  const auto feet_node =
      ParameterNode::load_file(options.models_dir / "devices/foot_switch_bridge.yaml");
  const auto feet_config = devices::FootSwitchBridgeConfig::load(feet_node);
  m.feet = std::make_unique<devices::FootSwitchEmulator>(feet_config);
  // Ideal sensors: the switches follow the contacts exactly (stuck faults still apply).
  auto switch_params = sensors::ContactSwitchParams::load(
      ParameterNode::load_file(options.models_dir / "sensors/contact_switches.yaml"));
  if (scenario.sensors == scenario::SensorMode::ideal) switch_params.bounce_duration_s = 0.0;
  m.foot_switches = std::make_unique<sensors::ContactSwitchBank>(
      switch_params, vehicle::Matrice100::kSwitches, seed + 2);
  m.feet_link = std::make_unique<transport::VirtualSerialDevice>(
      transport::VirtualSerialConfig{.link_path = dir / "feet",
                                     .baud_rate = feet_config.baud_rate,
                                     .throttle = true,
                                     .seed = seed + 1,
                                     .write_on_send = !lockstep_lines()});
  const auto cameras = cameras_of_role(options.models_dir, m.setup.role);
  if (!cameras.empty()) {
    if (!ground) {
      ground = std::make_unique<render::GroundAppearance>(
          render::load_ground_appearance(options.models_dir / "render/arena_appearance.yaml"));
      pattern = render::load_landing_pattern(options.models_dir / "arenas/landing_pattern.yaml");
    }
    // Lockstep: a frame is complete at the autonomy before the period's broadcast.
    const auto mode = scenario.clock.kind == clock::ClockKind::kLockstep
                          ? firmware_bridge::camera::DeliveryMode::lockstep
                          : firmware_bridge::camera::DeliveryMode::realtime;
    m.cameras =
        std::make_unique<MavCameras>(cameras, options.camera_scale, *ground, dir, mode, seed + 2);
  }
}

// What the cameras see at `t_s`: the landing vehicle and the other MAVs.
render::Scene RunSession::Impl::scene_at(double t_s) const {
  render::Scene scene;
  if (landing_vehicle) {
    const Eigen::Vector3d top = landing_vehicle->platform_top_world_m(t_s);
    render::add_landing_vehicle(scene, pattern, top.head<2>(),
                                landing_vehicle->pose_at(t_s).heading_rad);
  }
  return scene;
}

void RunSession::Impl::capture_frames(std::int64_t t_ns) {
  std::optional<render::Scene> scene;
  for (auto& m : mavs) {
    if (!m->cameras || !m->cameras->due(t_ns)) continue;
    if (!scene) scene = scene_at(t_ns * 1e-9);
    const auto s = m->body->state();
    m->cameras->capture_due(t_ns, *scene, render::Pose{s.p_world_m, s.q_world_body}, late);
  }
}

void RunSession::Impl::start_autonomy(MavSlot& m) {
  const fs::path dir = options.out_dir / "devices" / m.setup.id;
  const fs::path config = options.out_dir / (m.setup.id + "-autonomy.yaml");
  AutonomyDevices devices{
      .fc_device = fs::absolute(dir / "fc"),
      .feet_device = fs::absolute(dir / "feet"),
      .cameras = {},
      .synchronous_perception = scenario.clock.kind == clock::ClockKind::kLockstep,
      .downlink_port = radio->downlink_port(m.setup.id)};
  devices.corrections_port = radio->corrections_port(m.setup.id);
  // A picking MAV's colour camera has no model in the autonomy's perception (no picking
  // mission yet): its stream stays in the device map but is not handed to the autonomy.
  if (m.cameras && m.setup.role != "picking") devices.cameras = m.cameras->streams();
  if (m.payload) devices.payload_bus = m.payload->host_address();
  std::ofstream(config) << autonomy_config_yaml(m.setup, fs::absolute(options.models_dir), devices,
                                                origin);
  m.autonomy = std::make_unique<supervisor::ChildProcess>(supervisor::ChildSpec{
      .name = "autonomy-" + m.setup.id,
      .argv = {options.autonomy_binary.string(), "--config", config.string(), "--verbose"},
      .log_path = options.out_dir / "logs" / ("autonomy-" + m.setup.id + ".log")});
}

void RunSession::Impl::step_physics() {
  world->step();
  const std::int64_t t_ns = now_ns();
  const double t_s = world->time_s();
  for (std::size_t i = 0; i < mavs.size(); ++i)
    heights[i].height_m = mavs[i]->body->state().p_world_m.z() - mavs[i]->rest_z_m;
  fault_injector->step(t_s, heights);
  for (auto& m : mavs) {
    m->adapter->update(t_s);
    m->fc->step(t_ns);
    std::vector<devices::TimedBytes> out;
    m->fc->pop_due(t_ns, out);
    for (const auto& frame : out) m->fc_link->send(frame.bytes, sim_time_point(frame.t_ns));
    std::uint8_t bits = 0;
    const auto& switches = m->body->foot_switches();
    for (std::size_t i = 0; i < switches.size(); ++i)
      bits |= static_cast<std::uint8_t>(switches[i] ? 1u << i : 0u);
    bits = m->foot_switches->step(step_ns * 1e-9, bits);
    if (m->payload) m->payload->step(t_s, step_ns * 1e-9);
    const auto feet_bytes = m->feet->update(t_s, bits);
    if (!feet_bytes.empty()) m->feet_link->send(feet_bytes, sim_time_point(t_ns));
    const double tilt = tilt_deg(m->body->state().q_world_body);
    if (m->ever_airborne) m->max_tilt_deg = std::max(m->max_tilt_deg, tilt);
    if (m->body->flight_controller().status() == vehicle::FlightStatus::kInAir)
      m->ever_airborne = true;
  }
  radio->step(t_ns);
  capture_frames(t_ns);
}

void RunSession::Impl::write_outputs(std::int64_t t_ns) {
  // Foot switches first, the flight controller's broadcast last: it closes the period.
  for (auto& m : mavs) m->feet_link->service(sim_time_point(t_ns));
  for (auto& m : mavs) {
    if (m->cameras) m->cameras->service();
  }
  radio->write_outputs(t_ns);  // corrections due by t reach the autonomies before the broadcast
  for (auto& m : mavs) m->fc_link->service(sim_time_point(t_ns));
}

// Lockstep replies. Until the autonomy's first movement frame (the
// handshake), each request it waits on is the period's reply; once its control
// loop streams, only the movement frame that ends each step is, and requests
// inside a step are answered within the period. Every ACK goes out at once:
// before the first broadcast the driver times its requests on the local clock,
// so an ACK held back for a period of physics could time out under load and be
// asked for again, which changed the recording.
std::uint64_t RunSession::Impl::replies(const MavSlot& m) const {
  const auto& c = m.fc->counters();
  const std::uint64_t movement = c.movement_accepted + c.movement_ignored;
  return m.streaming ? movement : movement + c.acks_sent;
}

// Sends what the emulator has answered so far without waiting for the next
// physics step: the requester blocks on it while simulated time stands still.
void RunSession::Impl::answer_now(MavSlot& m, std::int64_t t_ns) {
  const std::int64_t horizon_ns = t_ns + steps_per_period * step_ns;
  std::vector<devices::TimedBytes> out;
  m.fc->pop_due(horizon_ns, out);
  if (out.empty()) return;
  for (const auto& frame : out) m.fc_link->send(frame.bytes, sim_time_point(t_ns));
  m.fc_link->flush_to_driver(sim_time_point(horizon_ns));
}

// Returns true when the period's reply came (one_reply) or any byte was taken.
bool RunSession::Impl::pump_inputs(MavSlot& m, std::int64_t t_ns, bool one_reply) {
  std::array<std::uint8_t, 4096> buffer{};
  // Simulated time stands still while the rig waits for a reply; the bytes the
  // autonomy sends meanwhile cross the line within the coming period (the line
  // rate still bounds how many), and the emulator sees them at t.
  const std::int64_t line_horizon_ns = t_ns + steps_per_period * step_ns;
  for (;;) {
    const std::size_t n =
        m.fc_link->receive(buffer, sim_time_point(t_ns), sim_time_point(line_horizon_ns));
    if (n == 0) break;
    m.fc_inbox.insert(m.fc_inbox.end(), buffer.begin(), buffer.begin() + n);
  }
  if (!one_reply) {
    const std::vector<std::uint8_t> all(m.fc_inbox.begin(), m.fc_inbox.end());
    m.fc_inbox.clear();
    m.fc->receive(all, t_ns);
    return !all.empty();
  }
  // Lockstep: the emulator takes the bytes up to the period's reply and no
  // further; anything after it waits for the next period. How much one read
  // gets depends on wall-clock timing; which period each frame lands in must not.
  const std::uint64_t before = replies(m);
  auto acks = [&] { return m.fc->counters().acks_sent + m.fc->counters().acks_resent; };
  std::uint64_t acks_answered = acks();
  while (!m.fc_inbox.empty() && replies(m) == before) {
    const std::uint8_t byte = m.fc_inbox.front();
    m.fc_inbox.pop_front();
    m.fc->receive(std::span(&byte, 1), t_ns);
    if (acks() != acks_answered) {
      answer_now(m, t_ns);
      acks_answered = acks();
    }
  }
  return replies(m) != before;
}

bool RunSession::Impl::wait_for_replies(std::int64_t period, std::chrono::nanoseconds timeout) {
  barrier.begin_period(period);
  const auto deadline = Clock::now() + timeout;
  const std::int64_t t_ns = now_ns();
  std::vector<bool> replied(mavs.size(), false);
  bool all = false;
  while (!g_stop) {
    all = true;
    for (std::size_t i = 0; i < mavs.size(); ++i) {
      MavSlot& m = *mavs[i];
      if (!m.autonomy || replied[i]) continue;
      if (pump_inputs(m, t_ns, /*one_reply=*/true)) {
        replied[i] = true;
        barrier.mark_reply(m.participant, period);
      } else if (!m.exit && !(m.exit = m.autonomy->poll())) {
        all = false;  // alive and not answered yet
      }
    }
    if (all || Clock::now() >= deadline) break;
    std::this_thread::sleep_for(50us);
  }
  barrier.wait(0ns);  // closes the period; counts the missed deadlines
  return all;
}

void RunSession::Impl::read_downlink() {
  for (const auto& datagram : radio->take_downlink()) {  // what the relay delivered to the ground
    const auto message = firmware_bridge::telemetry::decode_downlink(datagram);
    if (!message) continue;
    recording->downlink(*message);
    for (auto& m : mavs) {
      if (m->setup.id != message->vehicle) continue;
      if (message->height_offset_m) m->corrected_height_m = message->p_world_m[2];
      if (message->mission_state != m->mission_state) {
        m->mission_state = message->mission_state;
        series->mission_event(message->t_fc_s, m->setup.id, m->mission_state);
      }
      for (const auto& e : message->events) {
        if (e == "first_detection" && !m->t_first_detection_s)
          m->t_first_detection_s = message->t_fc_s;
      }
    }
  }
}

void RunSession::Impl::record_series(double t_s) {
  for (const auto& m : mavs) {
    const auto s = m->body->state();
    const Eigen::Vector3d x = s.q_world_body * Eigen::Vector3d::UnitX();
    series->pose(t_s, m->setup.id, record::BodyKind::mav, s.p_world_m.x(), s.p_world_m.y(),
                 s.p_world_m.z(), std::atan2(x.y(), x.x()));
    const double baro = m->adapter->state().height_above_takeoff_m;
    // True height of the feet above the ground plane (the platform is not ground).
    series->heights(t_s, m->setup.id, s.p_world_m.z() - m->rest_z_m, baro, m->corrected_height_m,
                    std::nan(""));
  }
  if (landing_vehicle) {
    const Eigen::Vector3d p = landing_vehicle->platform_top_world_m(t_s);
    series->pose(t_s, "landing_platform", record::BodyKind::target, p.x(), p.y(), p.z(),
                 landing_vehicle->pose_at(t_s).heading_rad);
  }
}

// The MAV's body is above the platform's top, within its corner radius.
bool RunSession::Impl::on_platform(const MavSlot& m, double t_s) const {
  if (!landing_vehicle) return false;
  const Eigen::Vector3d p = m.body->state().p_world_m;
  const Eigen::Vector3d top = landing_vehicle->platform_top_world_m(t_s);
  return p.z() > top.z() - 0.1 && std::hypot(p.x() - top.x(), p.y() - top.y()) <
                                      arena.landing_vehicle.platform_box_m.x() / 2 * std::sqrt(2.0);
}

std::optional<RunResult> RunSession::Impl::judge(double t_s) {
  RunResult r;
  if (const auto exit = radio->basestation_exit(); exit && !exit->ok()) {
    r.outcome = "crashed";
    r.detail = "basestation " + exit->describe();
    return r;
  }
  for (const auto& m : mavs) {
    if (m->max_tilt_deg > 70.0) {
      r.outcome = "crashed";
      r.detail = m->setup.id + " tilted beyond 70 deg";
      return r;
    }
    if (m->exit && !m->exit->ok()) {
      r.outcome = "crashed";
      r.detail = "autonomy of " + m->setup.id + " " + m->exit->describe();
      return r;
    }
    const auto& fc = m->body->flight_controller();
    const auto& switches = m->body->foot_switches();
    const int closed = static_cast<int>(std::count(switches.begin(), switches.end(), true));
    if (m->ever_airborne && !m->t_touchdown_s && closed >= 2 && on_platform(*m, t_s))
      m->t_touchdown_s = t_s;
    if (m->ever_airborne && !fc.motors_are_on() && closed >= 4) {
      const Eigen::Vector3d p = m->body->state().p_world_m;
      r.t_landed_s = t_s;
      r.t_touchdown_s = m->t_touchdown_s;
      if (landing_vehicle) {
        const Eigen::Vector3d top = landing_vehicle->platform_top_world_m(t_s);
        r.touchdown_offset_m = std::hypot(p.x() - top.x(), p.y() - top.y());
        if (on_platform(*m, t_s)) {
          r.outcome = "landed";
          r.detail = m->setup.id + " landed on the moving platform";
          return r;
        }
      }
      r.outcome = "aborted";
      r.detail = m->setup.id + " landed on the ground, not on the platform";
      return r;
    }
    if (m->exit && m->exit->ok()) {
      r.outcome = "aborted";
      r.detail = "autonomy of " + m->setup.id + " ended without landing on the platform";
      return r;
    }
  }
  if (t_s >= scenario.time_limit_s) {
    r.outcome = "timeout";
    r.detail =
        "time limit of " + std::to_string(static_cast<int>(scenario.time_limit_s)) + " s reached";
    for (const auto& m : mavs) r.detail += "; " + m->setup.id + " in " + m->mission_state;
    return r;
  }
  return std::nullopt;
}

void RunSession::Impl::progress(double t_s, double wall_s) const {
  if (!options.progress) return;
  char head[96];
  std::snprintf(head, sizeof head, "[rig] t=%.0f s  %.1fx real time", t_s,
                wall_s > 0 ? t_s / wall_s : 0.0);
  std::string line = head;
  for (const auto& m : mavs) {
    const auto p = m->body->state().p_world_m;
    char buf[160];
    std::snprintf(buf, sizeof buf, "  %s: %s (%.1f, %.1f, %.1f) m", m->setup.id.c_str(),
                  m->mission_state.c_str(), p.x(), p.y(), p.z());
    line += buf;
  }
  std::fprintf(stderr, "%s\n", line.c_str());
}

namespace {
nlohmann::json camera_map(const MavSlot& m) {
  nlohmann::json cams = nlohmann::json::object();
  if (m.cameras) {
    for (const auto& [name, uri] : m.cameras->streams()) cams[name] = uri;
  }
  return cams;
}
// The payload node's counters, its bus and the gripper's truth, for result.json.
nlohmann::json payload_summary(const MavPayload& p) {
  const auto& c = p.node().counters();
  const auto& bus = p.bus().stats();
  const auto held = p.gripper().held_body();
  return {{"bus", p.host_address()},
          {"status_sent", c.status_sent},
          {"heartbeats_sent", c.heartbeats_sent},
          {"magnet_commands", c.commands},
          {"rejected", c.rejected},
          {"command_timeouts", c.command_timeouts},
          {"dropped_bus_off", c.dropped_bus_off},
          {"bus_frames_sent", bus.frames_sent},
          {"bus_frames_received", bus.frames_received},
          {"bus_send_failures", bus.send_failures},
          {"bus_malformed", bus.malformed},
          {"foreign_frames", p.foreign_frames()},
          {"lidar_samples", p.lidar().samples()},
          {"magnet_on_s", p.magnet_on_s()},
          {"magnet_on_at_end", p.gripper().magnet_on()},
          {"holding_at_end", held.has_value()}};
}
}  // namespace

void RunSession::Impl::write_device_map() const {
  nlohmann::json map = {{"scenario", scenario.name}, {"vehicles", nlohmann::json::array()}};
  for (const auto& m : mavs) {
    nlohmann::json v = {{"id", m->setup.id},
                        {"flight_controller", fs::absolute(m->fc_link->link_path()).string()},
                        {"foot_switches", fs::absolute(m->feet_link->link_path()).string()},
                        {"baud", 230400},
                        {"app_id", m->setup.flight_controller.app_id},
                        {"cameras", camera_map(*m)}};
    // The payload node's bus, as a host (the bench driver) opens it.
    if (m->payload) v["payload_bus"] = m->payload->host_address();
    map["vehicles"].push_back(v);
  }
  map["downlink"] = "udp:127.0.0.1:" + std::to_string(radio->downlink_port(mavs.front()->setup.id));
  if (const auto gnss = radio->basestation_gnss_link())
    map["basestation"] = {{"gnss", fs::absolute(*gnss).string()}};
  const fs::path tmp = options.out_dir / "devices.json.tmp";
  std::ofstream(tmp) << map.dump(2) << "\n";
  fs::rename(tmp, options.out_dir / "devices.json");  // a reader never sees half a map
  std::printf("%s\n", map.dump().c_str());
  std::fflush(stdout);
}

void RunSession::Impl::write_result(const RunResult& r) const {
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json j = {{"scenario", scenario.name},
                      {"seed", scenario.seed},
                      {"clock", scenario.clock.to_string()},
                      {"outcome", r.outcome},
                      {"detail", r.detail},
                      {"t_landed_s", opt(r.t_landed_s)},
                      {"t_touchdown_s", opt(r.t_touchdown_s)},
                      {"t_first_detection_s", opt(r.t_first_detection_s)},
                      {"touchdown_offset_m", opt(r.touchdown_offset_m)},
                      {"max_tilt_deg", r.max_tilt_deg},
                      {"missed_deadlines", r.missed_deadlines},
                      {"sim_time_s", r.sim_time_s},
                      {"wall_time_s", r.wall_time_s}};
  nlohmann::json children = nlohmann::json::object();
  for (const auto& m : mavs) {
    const auto& c = m->fc->counters();
    children[m->setup.id] = {
        {"mission_state", m->mission_state},
        {"exit", m->exit ? m->exit->describe() : "stopped by the rig"},
        {"fc_requests", c.requests},
        {"fc_movement_accepted", c.movement_accepted},
        {"fc_movement_ignored", c.movement_ignored},
        {"fc_broadcasts", c.broadcasts_sent},
        {"fc_compass_failsafes", c.compass_failsafes},
        {"fc_refused_in_failsafe", c.refused_in_failsafe},
        {"fc_parser_frames", m->fc->parser_counters().frames},
        {"fc_parser_rejected_frames", m->fc->parser_counters().rejected_frames()}};
    if (m->payload) children[m->setup.id]["payload"] = payload_summary(*m->payload);
    if (m->cameras) {
      for (const auto& cam : m->cameras->counters()) {
        children[m->setup.id]["cameras"][cam.name] = {
            {"exposures", cam.exposures},
            {"published", cam.published},
            {"skipped_late", cam.skipped_late},
            {"frames_sent", cam.stream.frames_sent},
            {"frames_dropped", cam.stream.frames_dropped},
            {"frames_unread", cam.stream.frames_unread},
            {"lockstep_timeouts", cam.stream.lockstep_timeouts}};
      }
    }
  }
  j["vehicles"] = children;
  j["recording"] = nlohmann::json::parse(recording->summary_json());
  nlohmann::json fault_events = nlohmann::json::array();
  for (const auto& e : fault_injector->schedule().history()) {
    fault_events.push_back({{"t_s", e.t_s},
                            {"device", e.device},
                            {"kind", faults::to_string(e.kind)},
                            {"phase", faults::to_string(e.phase)}});
  }
  j["fault_events"] = fault_events;
  j["radio"] = radio->summary();
  // Write beside and rename: a crash never leaves half a result.
  const fs::path tmp = options.out_dir / "result.json.tmp";
  std::ofstream(tmp) << j.dump(2) << "\n";
  fs::rename(tmp, options.out_dir / "result.json");
}

RunResult RunSession::run() {
  auto& s = *impl_;
  const auto wall_start = Clock::now();
  const bool lockstep = s.scenario.clock.kind == clock::ClockKind::kLockstep;
  if (s.options.serve) s.write_device_map();
  if (!s.options.serve) {
    s.radio->start_basestation(s.options.basestation_binary);
    for (auto& m : s.mavs) {
      if (m->setup.start_autonomy) s.start_autonomy(*m);
    }
  }
  RunResult result;
  std::int64_t period = 0;
  auto last_progress = Clock::now();
  // The autonomy needs a moment to start and open its devices before time runs.
  bool started = s.options.serve || s.wait_for_replies(period, 20s);
  if (!started && !g_stop)
    std::fprintf(stderr, "[rig] no autonomy answered within 20 s of its start\n");
  // From here on only a movement frame ends a period and requests are answered at
  // once: the autonomy ends every control step with one, so each period holds exactly
  // one step whatever else (the handshake, control requests) that step asked. Were
  // ACKs to end periods too, a step with a request would take two periods, the rig
  // would run ahead of the autonomy, and how much the autonomy read ahead (radio
  // datagrams, foot switches) would depend on thread timing.
  for (auto& m : s.mavs) m->streaming = true;
  for (;; ++period) {
    if (g_stop) {
      result.outcome = "aborted";
      result.detail = "stopped by a signal";
      break;
    }
    for (int i = 0; i < s.steps_per_period; ++i) s.step_physics();
    const std::int64_t t_ns = s.now_ns();
    const double t_s = t_ns * 1e-9;
    s.write_outputs(t_ns);
    if (lockstep) {
      const auto timeout = std::chrono::nanoseconds(std::llround(s.scenario.reply_timeout_s * 1e9));
      s.wait_for_replies(period + 1, timeout);
      s.radio->wait_for_basestation(t_ns, timeout);
    } else {
      // Paced: follow the wall clock, taking what the autonomy sends meanwhile
      // (at least once a period, however late the rig runs).
      const auto due =
          wall_start + std::chrono::nanoseconds(std::llround(t_s / s.scenario.clock.scale * 1e9));
      for (auto& m : s.mavs) s.pump_inputs(*m, t_ns);
      while (Clock::now() < due) {
        std::this_thread::sleep_for(200us);
        for (auto& m : s.mavs) s.pump_inputs(*m, t_ns);
      }
      // A rig behind the wall clock drops exposures rather than slow the world
      // down: a real camera does not stop time while it is read out.
      s.late = Clock::now() - due >
               std::chrono::nanoseconds(std::llround(s.scenario.late_threshold_s * 1e9));
      for (auto& m : s.mavs) {
        if (m->autonomy && !m->exit) m->exit = m->autonomy->poll();
      }
    }
    for (auto& m : s.mavs) {
      if (m->payload) m->payload->receive(t_s);  // the host's magnet commands
    }
    s.radio->receive(t_ns);
    s.read_downlink();
    for (const auto& m : s.mavs) {
      s.recording->mav_truth(t_ns, m->setup.id, *m->body);
      s.recording->fc_counters(t_ns, m->setup.id, *m->fc, *m->fc_link);
      s.recording->feet_counters(t_ns, m->setup.id, *m->feet, *m->feet_link);
    }
    if (s.landing_vehicle) s.recording->platform_truth(t_ns, *s.landing_vehicle);
    s.recording->advance_to(t_ns);
    if (period % 2 == 0) s.record_series(t_s);
    if (period % 50 == 0) s.series->flush();
    if (Clock::now() - last_progress > 1s) {
      s.progress(t_s, std::chrono::duration<double>(Clock::now() - wall_start).count());
      last_progress = Clock::now();
    }
    if (s.options.serve) continue;
    if (auto judged = s.judge(t_s)) {
      result = *judged;
      break;
    }
  }
  result.sim_time_s = s.now_ns() * 1e-9;
  s.recording->finish(s.now_ns());  // the shutdown that follows is not part of the run
  s.stop_autonomies();
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  result.missed_deadlines = s.barrier.missed_deadlines();
  for (const auto& m : s.mavs) {
    result.max_tilt_deg = std::max(result.max_tilt_deg, m->max_tilt_deg);
    if (m->t_first_detection_s && !result.t_first_detection_s)
      result.t_first_detection_s = m->t_first_detection_s;
  }
  s.series->flush();
  s.write_result(result);
  if (!s.options.plot_script.empty()) {
    const std::string command = "'" + s.options.plot_script.string() + "' '" +
                                s.options.out_dir.string() + "' >> '" +
                                (s.options.out_dir / "logs/plot.log").string() + "' 2>&1";
    if (std::system(command.c_str()) != 0)
      std::fprintf(stderr, "[rig] plotting failed; see logs/plot.log\n");
  }
  return result;
}

}  // namespace rig::app
