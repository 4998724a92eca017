#include "rig/app/scenario_builder.hpp"

#include <algorithm>
#include <cstdio>
#include <numbers>

#include "firmware_bridge/params/parameter_file.hpp"
#include "firmware_bridge/transport/udp_endpoint.hpp"

namespace rig::app {

namespace fs = std::filesystem;
namespace transport = firmware_bridge::transport;
using firmware_bridge::params::ParameterNode;

namespace {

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

// A loopback port nobody uses now, for the payload node's CAN-over-UDP hub:
// `wanted` if it is free, else any.
std::uint16_t free_loopback_udp_port(std::uint16_t wanted) {
  if (wanted != 0) {
    try {
      return transport::UdpEndpoint(transport::UdpAddress{"127.0.0.1", wanted})
          .local_address()
          .port;
    } catch (const std::system_error& e) {
      std::fprintf(stderr, "[rig] payload bus port %u is taken (%s); using another\n",
                   unsigned{wanted}, e.what());
    }
  }
  return transport::UdpEndpoint(transport::UdpAddress{"127.0.0.1", 0}).local_address().port;
}

std::uint16_t port_or_zero(const std::map<std::string, std::uint16_t>& ports,
                           const std::string& key) {
  const auto it = ports.find(key);
  return it == ports.end() ? 0 : it->second;
}

FieldOrigin field_origin(const ParameterNode& arena) {
  const auto g = arena.child("geodetic");
  return {g.number("origin_latitude_deg"), g.number("origin_longitude_deg"),
          g.number("origin_height_m"), g.number("x_bearing_deg")};
}

firmware_bridge::field_frame::FieldFrame field_frame(const FieldOrigin& o) {
  return {{o.latitude_deg, o.longitude_deg, o.height_m},
          o.x_bearing_deg * std::numbers::pi / 180.0};
}

// Standing on the feet: the body origin sits above the ground by the feet's depth.
double feet_depth_m(const vehicle::Matrice100Params& p) {
  double depth = 0;
  for (const auto& foot : p.feet.positions_body_m)
    depth = std::max(depth, -foot.z() + p.feet.pad_box_m.z() / 2);
  return depth;
}

render::Colour colour_of(const std::string& name, const render::TreasureHuntLook& look) {
  const render::DiskColour c = name == "red"     ? render::DiskColour::red
                               : name == "green" ? render::DiskColour::green
                               : name == "blue"  ? render::DiskColour::blue
                                                 : render::DiskColour::yellow;
  return look.disk(c);
}

// The treasure hunt from the world's truth at this step. The disks are drawn where
// their bodies are (on the sand, on a base, in the box); a held one at the magnet's
// true face, so a swinging gripper shows in the picking camera as it is.
void add_treasure_hunt(render::Scene& scene, const world::TreasureHuntArena& hunt,
                       const render::TreasureHuntLook& look,
                       const std::vector<RunWorld::SceneMav>& mavs) {
  const auto& layout = hunt.layout();
  for (const auto& m : mavs)
    render::add_mav_shadow(scene, m.body->state().p_world_m, look.mav_diameter_m);
  render::add_treasure_drop_box(scene, look, layout.box_centre_world_m, layout.box_yaw_rad);
  for (const auto& o : layout.orange)
    render::add_orange_object(scene, look, o.centre_world_m, o.yaw_rad);
  for (std::size_t k = 0; k < layout.bases.size(); ++k) {
    const Eigen::Vector2d p = hunt.base_p_world_m(k);
    render::add_moving_base(scene, {p.x(), p.y(), 0.0}, look.base_size_m, look.base_height_m,
                            look.base_albedo, hunt.base_yaw_rad(k));
  }
  const auto& disks = hunt.disks();
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const render::Colour albedo = colour_of(disks.placement(i).colour, look);
    const payload::Gripper* holder = nullptr;
    for (const auto& m : mavs) {
      if (m.gripper && m.gripper->held_ode_body() == disks.ode_body(i)) holder = m.gripper;
    }
    if (holder) {
      const auto mav = std::find_if(mavs.begin(), mavs.end(),
                                    [holder](const auto& m) { return m.gripper == holder; });
      const auto state = mav->body->state();
      const Eigen::Vector3d magnet_body_m =
          state.q_world_body.inverse() * (holder->magnet_face_world_m() - state.p_world_m);
      render::add_held_disk(scene, {state.p_world_m, state.q_world_body}, magnet_body_m,
                            look.disk_diameter_m, albedo, &look.gripper);
    } else {
      render::add_disk(scene, disks.top_centre_world_m(i), look.disk_diameter_m, albedo);
    }
  }
}

// The start zone's outline, the drop zone's (the same paint; assumed) and the
// layout's coloured patches, painted once into the sand.
void paint_treasure_hunt(render::GroundAppearance& ground, const world::TreasureHuntLayout& layout,
                         const render::TreasureHuntLook& look) {
  auto& marks = ground.markings;
  const auto start = render::start_zone_markings(look, layout.start_zone.centre_world_m, 0.0);
  marks.insert(marks.end(), start.begin(), start.end());
  render::TreasureHuntLook drop_look = look;
  drop_look.start_zone_size_m = layout.drop_zone.size_m;
  const auto drop = render::start_zone_markings(drop_look, layout.drop_zone.centre_world_m, 0.0);
  marks.insert(marks.end(), drop.begin(), drop.end());
  for (const auto& p : layout.paint) {
    render::Marking m;
    m.kind = render::Marking::Kind::rectangle;
    m.a_world_m = p.centre_world_m;
    m.b_world_m = {0.5 * p.length_m, 0.5 * p.width_m};
    m.yaw_rad = p.yaw_rad;
    m.colour = p.rgb.cast<float>();
    marks.push_back(m);
  }
  ground.marking_map = render::MarkingMap(marks, ground.marking_map.texel_m());
}

}  // namespace

render::Scene RunWorld::scene_at(double t_s) const {
  render::Scene scene;
  if (landing_vehicle) {
    const Eigen::Vector3d top = landing_vehicle->platform_top_world_m(t_s);
    render::add_landing_vehicle(scene, pattern, top.head<2>(),
                                landing_vehicle->pose_at(t_s).heading_rad);
  }
  if (treasure_hunt && look) add_treasure_hunt(scene, *treasure_hunt, *look, scene_mavs);
  return scene;
}

ScenarioBuilder::ScenarioBuilder(const scenario::Scenario& scenario, BuilderOptions options)
    : scenario_(scenario), options_(std::move(options)) {}

RunWorld ScenarioBuilder::build_world() const {
  const auto arena_root =
      ParameterNode::load_file(options_.models_dir / "arenas" / (scenario_.arena + ".yaml"));
  const FieldOrigin origin = field_origin(arena_root);
  RunWorld w{.arena = world::ArenaParams::load(arena_root),
             .origin = origin,
             .field = field_frame(origin)};
  const auto physics = world::WorldParams::load_default(options_.models_dir.string());
  w.step_ns = std::llround(physics.step_s * 1e9);
  w.steps_per_period = static_cast<int>(std::lround(scenario_.control_period_s / physics.step_s));
  auto params = physics;
  params.wind.steady_world_m_s = scenario_.wind.steady_world_m_s;
  if (scenario_.wind.gust_std_m_s > 0) {
    params.wind.gust_std_horizontal_m_s = scenario_.wind.gust_std_m_s;
    params.wind.gust_correlation_time_s = scenario_.wind.gust_correlation_time_s;
  }
  w.world = std::make_unique<world::World>(params, scenario_.seed);
  world::apply_arena_ground(*w.world, w.arena);
  if (scenario_.landing_vehicle.enabled) {
    w.landing_vehicle = std::make_unique<world::LandingVehicle>(
        *w.world, w.arena.landing_vehicle, scenario_.landing_vehicle.start_s_m);
  }
  if (!scenario_.disks.empty()) {
    w.disks = std::make_unique<world::Disks>(
        *w.world,
        world::DiskFieldParams::load_named(options_.models_dir.string(), scenario_.disks));
  }
  if (!scenario_.treasure_hunt.empty()) {
    const auto hunt = world::TreasureHuntArenaParams::load_named(options_.models_dir.string(),
                                                                 scenario_.treasure_hunt);
    const int number = world::layout_for_seed(hunt, scenario_.seed);
    w.treasure_hunt = std::make_unique<world::TreasureHuntArena>(
        *w.world, hunt, world::generate_layout(hunt, w.arena, number));
    std::fprintf(stderr, "[rig] treasure hunt: layout %d of %zu (%s)\n", number,
                 hunt.layout_seeds.size(), scenario_.treasure_hunt.c_str());
  }
  if (scenario_.sensors == scenario::SensorMode::realistic) {
    w.navigation = sensors::NavigationSensorParams::load(options_.models_dir / "sensors");
    w.atmosphere = std::make_unique<sensors::GnssAtmosphericError>(
        w.navigation->atmosphere, w.world->derive_seed("gnss/atmosphere"));
  }
  return w;
}

std::unique_ptr<RadioNetwork> ScenarioBuilder::build_radio(const RunWorld& w) const {
  fs::create_directories(options_.out_dir / "logs");
  const RadioNetworkSetup setup{
      .models_dir = options_.models_dir,
      .out_dir = options_.out_dir,
      .arena = scenario_.arena,
      .seed_for = [&w](std::string_view name) { return w.world->derive_seed(name); },
      .period_ns = w.period_ns(),
      .radio_override = scenario_.radio,
      .basestation = scenario_.basestation,
      .atmosphere = w.atmosphere.get(),
      .preferred_udp_ports = options_.preferred_udp_ports};
  return std::make_unique<RadioNetwork>(setup, w.field);
}

std::unique_ptr<Mav> ScenarioBuilder::build_mav(RunWorld& w, const scenario::VehicleSetup& setup,
                                                SceneCache& scenes, const bool& late) const {
  auto m = std::make_unique<Mav>();
  m->setup = setup;
  const auto params = vehicle::Matrice100Params::load_default(options_.models_dir.string());
  m->rest_z_m = feet_depth_m(params);
  const Eigen::Vector3d start = setup.start_p_world_m + Eigen::Vector3d(0, 0, m->rest_z_m);
  m->body =
      std::make_unique<vehicle::Matrice100>(*w.world, params, setup.id, start, setup.start_yaw_rad);
  m->adapter = std::make_unique<aircraft::FcVehicleAdapter>(*m->body, w.field, 0.0);
  m->adapter->set_rc_mode(rc_mode(setup.flight_controller.rc_mode));
  add_sensors(w, *m);
  if (setup.role == "picking") add_payload(w, *m);
  add_flight_controller(w, *m);
  add_foot_switches(w, *m);
  w.scene_mavs.push_back(
      {m->body.get(), m->devices.payload ? &m->devices.payload->payload().gripper() : nullptr});
  add_cameras(w, *m, scenes, late);
  return m;
}

// The N1's estimate (realistic sensors) and its magnetometer, which runs in both
// sensor modes: its disturbance flag drives the compass failsafe. Ideal sensors:
// no noise and no residual hard iron.
void ScenarioBuilder::add_sensors(const RunWorld& w, Mav& m) const {
  const std::string& id = m.setup.id;
  if (w.atmosphere) {
    m.adapter->use_realistic_sensors(*w.navigation, *w.atmosphere,
                                     w.world->derive_seed(id + "/nav"));
  }
  auto mag = sensors::MagnetometerParams::load(
      ParameterNode::load_file(options_.models_dir / "sensors/magnetometer.yaml"));
  if (scenario_.sensors == scenario::SensorMode::ideal) {
    mag.noise_density_gauss_sqrt_hz = 0.0;
    mag.hard_iron_sigma_gauss = 0.0;
  }
  m.adapter->use_magnetometer(mag, w.world->derive_seed(id + "/mag"));
}

// Lockstep: the autonomy sees a line's bytes only at the period boundary, foot
// switches before the broadcast; written as they crossed, the broadcast that
// closes a period reached it mid-period and its step raced the foot switches.
bool ScenarioBuilder::lockstep_lines() const {
  return scenario_.clock.kind == clock::ClockKind::kLockstep;
}

fs::path ScenarioBuilder::device_dir(const Mav& m) const {
  return options_.out_dir / "devices" / m.setup.id;
}

void ScenarioBuilder::add_flight_controller(const RunWorld& w, Mav& m) const {
  const auto params = devices::FlightControllerParams::load_file(options_.models_dir /
                                                                 "devices/flight_controller.yaml");
  devices::FlightControllerScenario fc_scenario;
  fc_scenario.app_id = m.setup.flight_controller.app_id;
  fc_scenario.app_key_hex = m.setup.flight_controller.app_key_hex;
  auto emulator =
      std::make_unique<devices::FlightControllerEmulator>(params, fc_scenario, *m.adapter, 0);
  const auto baud = static_cast<std::uint32_t>(params.baud_rate);
  auto line = std::make_unique<transport::VirtualSerialDevice>(
      transport::VirtualSerialConfig{.link_path = device_dir(m) / "fc",
                                     .baud_rate = baud,
                                     .throttle = true,
                                     .seed = w.world->derive_seed(m.setup.id + "/fc/line"),
                                     .write_on_send = !lockstep_lines()});
  m.devices.fc = std::make_unique<FlightControllerDevice>(std::move(emulator), std::move(line),
                                                          *m.adapter, w.period_ns(), baud);
}

// Ideal sensors: the switches follow the contacts exactly (stuck faults still apply).
void ScenarioBuilder::add_foot_switches(const RunWorld& w, Mav& m) const {
  const auto config = devices::FootSwitchBridgeConfig::load(
      ParameterNode::load_file(options_.models_dir / "devices/foot_switch_bridge.yaml"));
  auto switch_params = sensors::ContactSwitchParams::load(
      ParameterNode::load_file(options_.models_dir / "sensors/contact_switches.yaml"));
  if (scenario_.sensors == scenario::SensorMode::ideal) switch_params.bounce_duration_s = 0.0;
  auto bank = std::make_unique<sensors::ContactSwitchBank>(
      switch_params, vehicle::Matrice100::kSwitches,
      w.world->derive_seed(m.setup.id + "/feet/switches"));
  auto line = std::make_unique<transport::VirtualSerialDevice>(
      transport::VirtualSerialConfig{.link_path = device_dir(m) / "feet",
                                     .baud_rate = config.baud_rate,
                                     .throttle = true,
                                     .seed = w.world->derive_seed(m.setup.id + "/feet/line"),
                                     .write_on_send = !lockstep_lines()});
  m.devices.feet = std::make_unique<FootSwitchDevice>(
      *m.body, std::move(bank), std::make_unique<devices::FootSwitchEmulator>(config),
      std::move(line), w.step_ns * 1e-9);
}

void ScenarioBuilder::add_cameras(RunWorld& w, Mav& m, SceneCache& scenes, const bool& late) const {
  const auto cameras = cameras_of_role(options_.models_dir, m.setup.role);
  if (cameras.empty()) return;
  if (!w.ground) {
    w.ground = std::make_unique<render::GroundAppearance>(
        render::load_ground_appearance(options_.models_dir / "render/arena_appearance.yaml"));
    w.pattern = render::load_landing_pattern(options_.models_dir / "arenas/landing_pattern.yaml");
    if (w.treasure_hunt) {
      w.look =
          render::load_treasure_hunt_look(options_.models_dir / "render/treasure_hunt_scene.yaml");
      paint_treasure_hunt(*w.ground, w.treasure_hunt->layout(), *w.look);
    }
  }
  // Lockstep: a frame is complete at the autonomy before the period's broadcast.
  const auto mode = scenario_.clock.kind == clock::ClockKind::kLockstep
                        ? firmware_bridge::camera::DeliveryMode::lockstep
                        : firmware_bridge::camera::DeliveryMode::realtime;
  const auto seed_for = [&w, &m](const std::string& camera) {
    return w.world->derive_seed(m.setup.id + "/cameras/" + camera);
  };
  auto set = std::make_unique<MavCameras>(cameras, options_.camera_scale, *w.ground, device_dir(m),
                                          mode, seed_for);
  m.devices.cameras = std::make_unique<CameraDevice>(std::move(set), *m.body, scenes, late);
}

void ScenarioBuilder::add_payload(RunWorld& w, Mav& m) const {
  const std::uint16_t wanted =
      port_or_zero(options_.preferred_udp_ports, m.setup.id + "/payload_bus");
  const std::string bus =
      m.setup.payload_bus.empty()
          ? "udp-hub:127.0.0.1:" + std::to_string(free_loopback_udp_port(wanted))
          : m.setup.payload_bus;
  auto payload = std::make_unique<MavPayload>(
      *w.world, m.body->ode_body(),
      MavPayloadSetup{.models_dir = options_.models_dir,
                      .id = m.setup.id,
                      .bus_address = bus,
                      .body_height_m = m.rest_z_m,
                      .switch_bounce = scenario_.sensors == scenario::SensorMode::realistic,
                      .seed = w.world->derive_seed(m.setup.id + "/payload")});
  m.devices.payload = std::make_unique<PayloadDevice>(std::move(payload), w.step_ns * 1e-9);
}

// camera_disconnect: each camera the MAV carries, by its name; a fault naming
// another ends the run at load time (exit 2, file and line).
void ScenarioBuilder::add_camera_faults(faults::FaultInjector& injector, Mav& m) const {
  MavCameras& cameras = m.devices.cameras->cameras();
  std::vector<faults::CameraHook> hooks;
  for (const auto& name : cameras.names()) {
    hooks.push_back({name, [&cameras, name](bool gone) { cameras.set_gone(name, gone); }});
  }
  injector.add_cameras(m.setup.id + "/cameras", std::move(hooks));
}

std::unique_ptr<faults::FaultInjector> ScenarioBuilder::build_faults(
    RunWorld& w, RadioNetwork& radio, const std::vector<std::unique_ptr<Mav>>& mavs) const {
  auto injector = std::make_unique<faults::FaultInjector>(faults::FaultSchedule::load(scenario_));
  injector->add_wind(w.world->wind());
  std::vector<std::string> ids;
  for (const auto& m : mavs) ids.push_back(m->setup.id);
  injector->add_radio(radio.relay(), ids, radio.has_basestation() ? kBasestationNode : "");
  if (w.atmosphere) injector->add_gnss_atmosphere(*w.atmosphere);
  for (const auto& m : mavs) {
    auto* nav = m->adapter->navigation();
    injector->add_mav({.id = m->setup.id,
                       .body = m->body.get(),
                       .magnetometer = m->adapter->magnetometer(),
                       .fc_link = &m->devices.fc->line(),
                       .feet_link = &m->devices.feet->line(),
                       .foot_switches = &m->devices.feet->switches(),
                       .gnss = nav ? &nav->receiver() : nullptr,
                       .baro = nav ? &nav->barometer() : nullptr});
    if (m->devices.payload) {
      MavPayload& p = m->devices.payload->payload();
      injector->add_lidar(m->setup.id + "/lidar", p.lidar().model());
      injector->add_switches(m->setup.id + "/gripper", p.rod_switch(), 1);
      injector->add_gripper(m->setup.id + "/gripper", p.gripper());
      injector->add_payload_node(m->setup.id + "/payload", p.node());
    }
    if (m->devices.cameras) add_camera_faults(*injector, *m);
  }
  for (const auto* f : injector->unbound()) {
    std::fprintf(stderr,
                 "[rig] %s: fault %s on %s: that device is not emulated in rig run yet; "
                 "ignored\n",
                 f->where.c_str(), std::string(faults::to_string(f->kind)).c_str(),
                 f->device.c_str());
  }
  return injector;
}

}  // namespace rig::app
