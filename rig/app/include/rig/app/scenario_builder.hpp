#pragma once
// From a scenario to the things a run is made of: the world (ODE world,
// arena ground, landing vehicle, disks, the shared GNSS atmosphere), the radio
// network, and per MAV its body, its N1 adapter and its device set
// (mav_devices.hpp). Nothing here starts a process; the devices open their
// ptys, sockets and buses as they are made.
//
//   ScenarioBuilder builder(scenario, {.models_dir = "models", .out_dir = run});
//   RunWorld world = builder.build_world();
//   auto radio = builder.build_radio(world);
//   auto mav = builder.build_mav(world, scenario.vehicles[0], scenes, late);
//
// Every random source takes its seed from the scenario's seed and its own name
// (seeds.hpp). Files: models/arenas/<arena>.yaml, models/world.yaml,
// models/vehicles/, models/sensors/, models/devices/, models/cameras/.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "firmware_bridge/field_frame/field_frame.hpp"
#include "rig/aircraft/fc_vehicle_adapter.hpp"
#include "rig/app/autonomy_config_writer.hpp"
#include "rig/app/mav_devices.hpp"
#include "rig/app/radio_network.hpp"
#include "rig/faults/fault_injector.hpp"
#include "rig/render/scene.hpp"
#include "rig/render/treasure_hunt.hpp"
#include "rig/scenario/scenario.hpp"
#include "rig/sensors/gnss_error.hpp"
#include "rig/sensors/navigation_sensors.hpp"
#include "rig/vehicle/matrice100.hpp"
#include "rig/world/disks.hpp"
#include "rig/world/landing_vehicle.hpp"
#include "rig/world/treasure_hunt_arena.hpp"
#include "rig/world/world.hpp"

namespace rig::app {

//! The world of a run and what every MAV shares.
struct RunWorld {
  world::ArenaParams arena{};
  FieldOrigin origin{};
  firmware_bridge::field_frame::FieldFrame field{{0, 0, 0}, 0};
  std::unique_ptr<world::World> world{};
  std::unique_ptr<world::LandingVehicle> landing_vehicle{};  //!< if the scenario enables it
  std::unique_ptr<world::Disks> disks{};                     //!< if the scenario names a field
  //! The Challenge 3 arena (treasure_hunt:), its layout chosen by the scenario's seed.
  std::unique_ptr<world::TreasureHuntArena> treasure_hunt{};
  std::unique_ptr<sensors::GnssAtmosphericError> atmosphere{};  //!< sensors: realistic
  //! sensors: realistic: the models behind each N1's estimate (models/sensors/).
  std::optional<sensors::NavigationSensorParams> navigation{};
  std::int64_t step_ns = 1'000'000;  //!< physics step [ns]
  int steps_per_period = 20;         //!< physics steps per control period
  //! Loaded once, if some MAV has cameras: the arena's look and the landing pattern.
  std::unique_ptr<render::GroundAppearance> ground{};
  render::LandingPattern pattern{};
  //! Loaded with the cameras in a treasure hunt: how its objects look.
  std::optional<render::TreasureHuntLook> look{};
  //! A MAV as the cameras see it: its body (and shadow), its gripper (the disk it holds).
  struct SceneMav {
    const vehicle::Matrice100* body = nullptr;
    const payload::Gripper* gripper = nullptr;  //!< picking MAVs
  };
  std::vector<SceneMav> scene_mavs{};

  std::int64_t now_ns() const { return world->steps() * step_ns; }
  std::int64_t period_ns() const { return steps_per_period * step_ns; }
  //! What the cameras see at `t_s`: the landing vehicle with its pattern; in a treasure
  //! hunt the disks where the world has them (a held one under its gripper), the bases,
  //! the orange objects, the drop box and every MAV's shadow.
  render::Scene scene_at(double t_s) const;
};

//! One MAV: its body, the N1's view of it, its devices.
struct Mav {
  scenario::VehicleSetup setup{};
  std::unique_ptr<vehicle::Matrice100> body;
  std::unique_ptr<aircraft::FcVehicleAdapter> adapter;
  MavDevices devices{};
  double rest_z_m = 0;  //!< body height when standing on its feet on the ground [m]
  //! True height of the feet above the ground plane (the platform is not ground) [m].
  double feet_height_m() const { return body->state().p_world_m.z() - rest_z_m; }
};

struct BuilderOptions {
  std::filesystem::path models_dir{};  //!< models/
  std::filesystem::path out_dir{};     //!< the run folder (devices/<id>/ holds the links)
  double camera_scale = 1.0;           //!< camera resolution factor
  //! UDP ports to use where free, by "<mav>/downlink" and "<mav>/payload_bus" (a restarted
  //! `rig serve` keeps those of its devices.json); the others get a free port.
  std::map<std::string, std::uint16_t> preferred_udp_ports{};
};

class ScenarioBuilder {
 public:
  ScenarioBuilder(const scenario::Scenario& scenario, BuilderOptions options);

  //! Throws firmware_bridge::params::ParameterError naming file and line.
  RunWorld build_world() const;
  //! The relay, the ground station and (basestation: true) the base station's receiver.
  std::unique_ptr<RadioNetwork> build_radio(const RunWorld& world) const;
  //! The MAV standing on its feet at its start, with its devices open.
  //! `scenes` and `late` feed its cameras.
  std::unique_ptr<Mav> build_mav(RunWorld& world, const scenario::VehicleSetup& setup,
                                 SceneCache& scenes, const bool& late) const;
  //! The scenario's fault schedule bound to the run's devices, sensors, vehicles and
  //! wind (docs/faults.md); faults on devices the run does not emulate are reported.
  std::unique_ptr<faults::FaultInjector> build_faults(
      RunWorld& world, RadioNetwork& radio, const std::vector<std::unique_ptr<Mav>>& mavs) const;

 private:
  void add_sensors(const RunWorld& world, Mav& mav) const;
  void add_flight_controller(const RunWorld& world, Mav& mav) const;
  void add_foot_switches(const RunWorld& world, Mav& mav) const;
  void add_cameras(RunWorld& world, Mav& mav, SceneCache& scenes, const bool& late) const;
  void add_payload(RunWorld& world, Mav& mav) const;
  void add_camera_faults(faults::FaultInjector& injector, Mav& mav) const;
  std::filesystem::path device_dir(const Mav& mav) const;
  bool lockstep_lines() const;

  const scenario::Scenario& scenario_;
  BuilderOptions options_;
};

}  // namespace rig::app
