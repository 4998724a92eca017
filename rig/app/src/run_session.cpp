#include "rig/app/run_session.hpp"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>

#include "rig/app/autonomy_process.hpp"
#include "rig/app/ground_station.hpp"
#include "rig/app/judge.hpp"
#include "rig/app/period_pump.hpp"
#include "rig/app/run_records.hpp"
#include "rig/app/scenario_builder.hpp"
#include "rig/app/treasure_hunt_judge.hpp"

namespace rig::app {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

std::atomic<bool> g_stop{false};

std::chrono::nanoseconds seconds(double s) {
  return std::chrono::nanoseconds(std::llround(s * 1e9));
}

}  // namespace

// The parts of a run (docs/architecture.md) and the order they are called in.
struct RunSession::Impl final : PeriodWorld {
  scenario::Scenario scenario;
  RunOptions options;
  ScenarioBuilder builder;
  RunWorld world;
  bool late = false;  // the pump's, read by the cameras: a paced rig running behind
  SceneCache scenes{[this](double t_s) { return world.scene_at(t_s); }};
  std::unique_ptr<RadioNetwork> radio;
  std::vector<std::unique_ptr<Mav>> mavs;
  std::vector<std::unique_ptr<AutonomyLine>> autonomies;  // one per MAV
  DeviceSchedule devices;
  std::unique_ptr<faults::FaultInjector> faults;
  std::vector<faults::VehicleHeight> heights;  // the truth the fault conditions read
  std::unique_ptr<Judge> judge;
  std::vector<int> collisions;  // per MAV: airframe contacts begun with anything but the ground
  std::unique_ptr<GroundStation> ground;
  std::unique_ptr<live::LiveServer> live;  // --live; outlives the recording that feeds it
  std::unique_ptr<RunRecords> records;     // RUN/run.mcap, RUN/series/
  std::unique_ptr<PeriodPump> pump;
  nlohmann::json radio_at_end;  // the relay's counters when the run ended, before the shutdown
  // rig.inject_fault calls from the live view's I/O thread, taken by step().
  struct Injection {
    std::string request;
    live::ServiceResponder reply;
  };
  std::mutex injections_mutex;
  std::vector<Injection> injections;
  std::atomic<bool> injection_waiting{false};
  nlohmann::json injected = nlohmann::json::array();  // result.json's injected_faults

  Impl(scenario::Scenario s, RunOptions o);
  void build_mavs();
  void open_live();
  void offer_inject_fault();
  void wait_for_viewer();
  void take_injections(double t_s);
  void open_pump();

  // PeriodWorld
  void step() override;
  std::int64_t now_ns() const override { return world.now_ns(); }
  void write_outputs(std::int64_t t_ns) override { devices.write_outputs(t_ns); }
  void settle(std::int64_t t_ns, std::chrono::nanoseconds timeout) override {
    radio->wait_for_basestation(t_ns, timeout);
  }
  void receive(std::int64_t t_ns) override;
  void count_collisions();

  RunSample sample(double t_s) const;
  ProcessStates processes() const;
  void start_processes();
  void stop_processes();
  std::vector<MavReport> reports() const;
  void write_device_map() const;
  void write_result(const RunResult& r) const;
  void progress(double t_s, double wall_s) const;
};

RunSession::Impl::Impl(scenario::Scenario s, RunOptions o)
    : scenario(std::move(s)),
      options(std::move(o)),
      builder(scenario, {.models_dir = options.models_dir,
                         .out_dir = options.out_dir,
                         .camera_scale = options.camera_scale,
                         .preferred_udp_ports = options.preferred_udp_ports}),
      world(builder.build_world()) {
  radio = builder.build_radio(world);
  build_mavs();
  if (options.live) open_live();
  records = std::make_unique<RunRecords>(options.models_dir, options.out_dir, world, mavs,
                                         options.record_cameras_hz, live.get());
  faults = builder.build_faults(world, *radio, mavs);
  faults->schedule().add_event_listener([this](const faults::FaultEvent& e) {
    std::fprintf(stderr, "[rig] t=%.3f s fault %s %s on %s\n", e.t_s,
                 std::string(faults::to_string(e.kind)).c_str(),
                 std::string(faults::to_string(e.phase)).c_str(), e.device.c_str());
    records->fault_event(e.t_s, e.device, faults::to_string(e.kind), faults::to_string(e.phase));
  });
  const double platform_radius_m =
      world.arena.landing_vehicle.platform_box_m.x() / 2 * std::sqrt(2.0);
  std::optional<TreasureHuntField> field;
  if (world.treasure_hunt) field = TreasureHuntField::of(*world.treasure_hunt);
  judge = make_judge(scenario.judge, options.models_dir, platform_radius_m, scenario.time_limit_s,
                     field ? &*field : nullptr);
  collisions.assign(mavs.size(), 0);
  open_pump();
}

void RunSession::Impl::build_mavs() {
  std::vector<std::string> ids;
  for (const auto& setup : scenario.vehicles) {
    mavs.push_back(builder.build_mav(world, setup, scenes, late));
    radio->add_mav(setup.id);
    autonomies.push_back(std::make_unique<AutonomyLine>(*mavs.back()));
    heights.push_back({setup.id, 0.0});
    ids.push_back(setup.id);
  }
  for (const auto& m : mavs) {
    for (Device* d : m->devices.all()) devices.add(*d);
  }
  devices.add(*radio);
  ground = std::make_unique<GroundStation>(ids);
}

// The live view listens before the recording declares its channels; RUN/live.json
// says where (the port actually bound, for --live :0).
void RunSession::Impl::open_live() {
  live = std::make_unique<live::LiveServer>(
      live::load_live_server_options(options.models_dir, *options.live));
  write_json_atomically(options.out_dir / "live.json", {{"url", live->url()}});
  std::fprintf(stderr,
               "[rig] live view on %s (Foxglove: Open connection, Foxglove WebSocket, this URL)\n",
               live->url().c_str());
  // A fault started at a wall-clock moment would make a lockstep run irreproducible.
  if (scenario.clock.kind != clock::ClockKind::kLockstep) offer_inject_fault();
}

// --live-wait: the clock starts when a viewer has subscribed (or the wait is over).
void RunSession::Impl::wait_for_viewer() {
  std::fprintf(stderr, "[rig] waiting up to %.0f s for a viewer to subscribe on %s\n",
               options.live_wait_s, live->url().c_str());
  const auto wait = std::chrono::milliseconds(std::llround(options.live_wait_s * 1e3));
  if (!live->wait_for_subscriber(wait))
    std::fprintf(stderr, "[rig] no viewer subscribed; the run starts without one\n");
}

// rig.inject_fault: a fault entry as in a scenario's faults: list, as JSON.
void RunSession::Impl::offer_inject_fault() {
  const live::ServiceDefinition definition{
      .name = "rig.inject_fault",
      .type = "hilrig/InjectFault",
      .request_schema =
          R"({"type":"object","title":"a fault entry as in a scenario's faults: list )"
          R"((docs/faults.md); without at_s or when it starts now",)"
          R"("properties":{"device":{"type":"string"},"kind":{"type":"string"},)"
          R"("at_s":{"type":"number"},"duration_s":{"type":"number"}},)"
          R"("required":["device","kind"]})",
      .response_schema = R"({"type":"object","properties":{"index":{"type":"integer"},)"
                         R"("device":{"type":"string"},"kind":{"type":"string"},)"
                         R"("requested_at_s":{"type":"number"}},)"
                         R"("required":["index","device","kind","requested_at_s"]})"};
  live->add_service(definition, [this](std::string request, live::ServiceResponder reply) {
    std::lock_guard lock(injections_mutex);
    injections.push_back({std::move(request), std::move(reply)});
    injection_waiting = true;
  });
}

// On the pump's thread, before the schedule is evaluated: validated as the
// scenario's entries, answered, and kept for result.json.
void RunSession::Impl::take_injections(double t_s) {
  std::vector<Injection> taken;
  {
    std::lock_guard lock(injections_mutex);
    taken.swap(injections);
    injection_waiting = false;
  }
  for (auto& call : taken) {
    try {
      const auto index = faults->inject(call.request, "rig.inject_fault request", scenario, t_s);
      const auto& f = faults->schedule().faults()[index];
      const auto kind = std::string(faults::to_string(f.kind));
      injected.push_back({{"requested_at_s", t_s}, {"index", index}, {"request", call.request}});
      std::fprintf(stderr, "[rig] t=%.3f s rig.inject_fault: %s on %s accepted\n", t_s,
                   kind.c_str(), f.device.c_str());
      call.reply(
          {true,
           nlohmann::json{
               {"index", index}, {"device", f.device}, {"kind", kind}, {"requested_at_s", t_s}}
               .dump()});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "[rig] t=%.3f s rig.inject_fault refused: %s\n", t_s, e.what());
      call.reply({false, e.what()});
    }
  }
}

void RunSession::Impl::open_pump() {
  std::vector<ReplySource*> sources;
  for (auto& a : autonomies) sources.push_back(a.get());
  const PumpTiming timing{.lockstep = scenario.clock.kind == clock::ClockKind::kLockstep,
                          .scale = scenario.clock.scale,
                          .steps_per_period = world.steps_per_period,
                          .reply_timeout = seconds(scenario.reply_timeout_s),
                          .late_threshold = seconds(scenario.late_threshold_s)};
  pump = std::make_unique<PeriodPump>(timing, *this, sources, g_stop);
}

void RunSession::Impl::step() {
  world.world->step();
  const StepTime t{.t_ns = world.now_ns(), .t_s = world.world->time_s()};
  for (std::size_t i = 0; i < mavs.size(); ++i) heights[i].height_m = mavs[i]->feet_height_m();
  if (injection_waiting.load(std::memory_order_relaxed)) take_injections(t.t_s);
  faults->step(t.t_s, heights);
  devices.step(t);
  count_collisions();
  judge->observe(sample(t.t_s));
  late = pump->late();
}

void RunSession::Impl::receive(std::int64_t t_ns) {
  devices.receive(t_ns);
  for (const auto& datagram : radio->take_downlink()) {  // what the relay delivered to the ground
    const auto receipt = ground->take(datagram);
    if (receipt) records->downlink(*receipt);
  }
}

// The step's new contacts of each MAV's airframe (its own geoms: frame and feet;
// the gripper is its own actor and meant to touch disks) with anything but the ground.
void RunSession::Impl::count_collisions() {
  const auto& w = *world.world;
  for (const auto& e : w.truth().events) {
    if (e.kind != world::ContactEvent::Kind::kBegin) continue;
    for (std::size_t i = 0; i < mavs.size(); ++i) {
      const auto actor = mavs[i]->body->actor();
      const bool a = w.geom_owner(e.geom_a) == actor, b = w.geom_owner(e.geom_b) == actor;
      if (a == b) continue;  // neither, or the MAV touching itself
      const auto other = a ? e.geom_b : e.geom_a;
      if (other != w.ground_geom()) ++collisions[i];
    }
  }
}

RunSample RunSession::Impl::sample(double t_s) const {
  RunSample s{.t_s = t_s};
  for (const auto& m : mavs) {
    const auto state = m->body->state();
    const auto& feet = m->body->foot_switches();
    s.mavs.push_back(
        {.id = m->setup.id,
         .p_world_m = state.p_world_m,
         .q_world_body = state.q_world_body,
         .closed_foot_switches = static_cast<int>(std::count(feet.begin(), feet.end(), true)),
         .motors_on = m->body->flight_controller().motors_are_on(),
         .in_air = m->body->flight_controller().status() == vehicle::FlightStatus::kInAir,
         .magnet_on = m->devices.payload && m->devices.payload->payload().gripper().magnet_on(),
         .collisions = collisions.empty() ? 0 : collisions[s.mavs.size()]});
  }
  if (world.landing_vehicle)
    s.platform_top_world_m = world.landing_vehicle->platform_top_world_m(t_s);
  if (world.treasure_hunt) {
    const auto& disks = world.treasure_hunt->disks();
    for (std::size_t i = 0; i < disks.size(); ++i) {
      dBodyID b = disks.ode_body(i);
      const dReal* p = dBodyGetPosition(b);
      const dReal* v = dBodyGetLinearVel(b);
      DiskSample d{.p_world_m = {p[0], p[1], p[2]}, .v_world_m_s = {v[0], v[1], v[2]}};
      for (std::size_t k = 0; k < mavs.size(); ++k) {
        if (mavs[k]->devices.payload &&
            mavs[k]->devices.payload->payload().gripper().held_ode_body() == b)
          d.held_by = static_cast<int>(k);
      }
      s.disks.push_back(d);
    }
  }
  return s;
}

ProcessStates RunSession::Impl::processes() const {
  ProcessStates p{.basestation = radio->basestation_exit()};
  for (std::size_t i = 0; i < mavs.size(); ++i) {
    p.autonomy.push_back(autonomies[i]->exit());
    p.mission_state.push_back(ground->reports()[i].state);
  }
  return p;
}

void RunSession::Impl::start_processes() {
  radio->start_basestation(options.basestation_binary);
  const AutonomyLaunch launch{.binary = options.autonomy_binary,
                              .models_dir = options.models_dir,
                              .out_dir = options.out_dir,
                              .lockstep = scenario.clock.kind == clock::ClockKind::kLockstep,
                              .control_period_s = scenario.control_period_s,
                              // The trial's length and a minute to land: the autonomy's own
                              // flight-time guard must not end a 20-minute hunt at 10 min.
                              .max_flight_time_s = std::min(scenario.time_limit_s + 60.0, 7200.0)};
  for (std::size_t i = 0; i < mavs.size(); ++i) {
    // Each MAV's mission draws its random choices from the scenario's seed.
    AutonomyLaunch mav_launch = launch;
    mav_launch.mission_seed =
        world.world->derive_seed(mavs[i]->setup.id + "/mission") & ((1ULL << 62) - 1);
    if (mavs[i]->setup.start_autonomy) autonomies[i]->start(mav_launch, *radio, world.origin);
  }
}

// The autonomy releases control authority when asked to stop; the world keeps
// running (and its devices answering) until it has, for a few seconds at most.
void RunSession::Impl::stop_processes() {
  for (auto& a : autonomies) a->request_stop();
  pump->run_while(
      [&] {
        bool any = false;
        for (auto& a : autonomies) any = (a->has_process() && a->alive()) || any;
        return any;
      },
      3s);
  for (auto& a : autonomies) a->terminate(1s);
  radio->stop_basestation(1s);
}

std::vector<MavReport> RunSession::Impl::reports() const {
  std::vector<MavReport> out;
  for (std::size_t i = 0; i < mavs.size(); ++i)
    out.push_back({*mavs[i], ground->reports()[i], autonomies[i]->exit()});
  return out;
}

void RunSession::Impl::write_device_map() const {
  auto map = device_map_json(scenario, reports());
  map["downlink"] = "udp:127.0.0.1:" + std::to_string(radio->downlink_port(mavs.front()->setup.id));
  if (const auto gnss = radio->basestation_gnss_link())
    map["basestation"] = {{"gnss", fs::absolute(*gnss).string()}};
  write_json_atomically(options.out_dir / "devices.json", map);
  std::printf("%s\n", map.dump().c_str());
  std::fflush(stdout);
}

void RunSession::Impl::write_result(const RunResult& r) const {
  auto j = result_json(scenario, r, reports());
  j["recording"] = nlohmann::json::parse(records->summary_json());
  if (live) {
    live->stop();  // the counters are final once its connections are closed
    j["live"] = nlohmann::json::parse(live->stats_json());
    j["live"]["injected_faults"] = injected;
  }
  j["fault_events"] = fault_events_json(faults->schedule().history());
  if (auto score = judge->report(); !score.is_null()) j[scenario.judge] = std::move(score);
  // Counted over the run, as the recording: the world keeps stepping while the
  // processes stop (longer on a slow or sanitized build), which is not the run.
  j["radio"] = radio_at_end;
  if (const auto now = radio->summary(); now.contains("basestation"))
    j["radio"]["basestation"]["exit"] = now["basestation"]["exit"];
  j["ground_station"] = {{"malformed", ground->malformed()},
                         {"unknown_vehicle", ground->unknown_vehicle()}};
  write_json_atomically(options.out_dir / "result.json", j);
}

void RunSession::Impl::progress(double t_s, double wall_s) const {
  if (options.progress) std::fprintf(stderr, "%s\n", progress_line(t_s, wall_s, reports()).c_str());
}

void RunSession::request_stop() {
  g_stop = true;
}

RunSession::RunSession(scenario::Scenario scenario, RunOptions options)
    : impl_(std::make_unique<Impl>(std::move(scenario), std::move(options))) {}

RunSession::~RunSession() = default;

RunResult RunSession::run() {
  auto& s = *impl_;
  if (s.live && s.options.live_wait_s > 0) s.wait_for_viewer();
  const auto wall_start = Clock::now();
  s.pump->start_clock();
  if (s.options.serve) {
    s.write_device_map();
  } else {
    s.start_processes();
    // The autonomy needs a moment to start and open its devices before time runs.
    if (!s.pump->wait_for_start(20s) && !g_stop)
      std::fprintf(stderr, "[rig] no autonomy answered within 20 s of its start\n");
  }
  for (auto& m : s.mavs) m->devices.fc->link().start_streaming();
  RunResult result;
  auto last_progress = Clock::now();
  for (;;) {
    if (g_stop) {
      result.outcome = "aborted";
      result.detail = "stopped by a signal";
      break;
    }
    const std::int64_t period = s.pump->run_period();
    const std::int64_t t_ns = s.now_ns();
    s.records->period(t_ns, period, *s.ground);
    if (Clock::now() - last_progress > 1s) {
      s.progress(t_ns * 1e-9, std::chrono::duration<double>(Clock::now() - wall_start).count());
      last_progress = Clock::now();
    }
    if (s.options.serve) continue;
    if (const auto v = s.judge->verdict(s.sample(t_ns * 1e-9), s.processes())) {
      result = {.outcome = v->outcome,
                .success = v->success,
                .t_landed_s = v->t_landed_s,
                .t_touchdown_s = v->t_touchdown_s,
                .touchdown_offset_m = v->touchdown_offset_m,
                .detail = v->detail};
      break;
    }
  }
  result.sim_time_s = s.now_ns() * 1e-9;
  s.records->finish(s.now_ns());  // the shutdown that follows is not part of the run
  s.radio_at_end = s.radio->summary();
  s.stop_processes();
  result.wall_time_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  result.missed_deadlines = s.pump->missed_deadlines();
  result.max_tilt_deg = s.judge->max_tilt_deg();
  for (const auto& r : s.ground->reports()) {
    if (r.t_first_detection_s && !result.t_first_detection_s)
      result.t_first_detection_s = r.t_first_detection_s;
  }
  s.records->flush();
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
