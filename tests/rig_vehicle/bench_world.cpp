// Simulated seconds per wall second of the world with 1 or 4 MAVs (no cameras)
// and the moving landing vehicle, in lockstep (as fast as possible), with a
// trivial stand-in controller: 50 Hz setpoints that fly slow circles.
//   BM_World:         the world stepped directly
//   BM_LockstepLoop:  driven by rig_clock's ControlLoop (outputs in schedule
//                     order, FC broadcast last, barrier wait for each MAV's
//                     stand-in reply) to include the clock machinery
// Run: build-world/bench/bench_world --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "rig/clock/control_loop.hpp"
#include "rig/vehicle/matrice100.hpp"
#include "rig/world/landing_vehicle.hpp"

namespace {

std::string models_dir() {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  return std::string(source ? source : HILRIG_BENCH_SOURCE_DIR) + "/models";
}

struct Scene {
  explicit Scene(int mavs) {
    const std::string models = models_dir();
    rig::world::WorldParams wp = rig::world::WorldParams::load_default(models);
    wp.wind.steady_world_m_s = {3.0, 0.0, 0.0};
    wp.wind.gust_std_horizontal_m_s = 1.0;
    const auto mp = rig::vehicle::Matrice100Params::load_default(models);
    world = std::make_unique<rig::world::World>(wp, 1);
    vehicle = std::make_unique<rig::world::LandingVehicle>(
        *world, rig::world::ArenaParams::load_named(models, "mbzirc2017").landing_vehicle);
    for (int i = 0; i < mavs; ++i) {
      fleet.push_back(std::make_unique<rig::vehicle::Matrice100>(
          *world, mp, "mav" + std::to_string(i), Eigen::Vector3d(5.0 * i, -20.0, 0.28), 0.0));
      fleet.back()->flight_controller().take_off();
    }
    world->step_until(10.0);  // all in the air
  }
  // The stand-in controller: one setpoint per MAV.
  void control() {
    for (auto& m : fleet) {
      rig::vehicle::FlightControllerSetpoint sp;
      sp.horizontal = rig::vehicle::HorizontalMode::kVelocity;
      sp.vertical = rig::vehicle::VerticalMode::kHeight;
      sp.z = 5.0;
      sp.x = 2.0 * std::cos(0.2 * world->time_s());
      sp.y = 2.0 * std::sin(0.2 * world->time_s());
      m->flight_controller().set_setpoint(sp, world->time_s());
    }
  }
  std::unique_ptr<rig::world::World> world;
  std::unique_ptr<rig::world::LandingVehicle> vehicle;
  std::vector<std::unique_ptr<rig::vehicle::Matrice100>> fleet;
};

void BM_World(benchmark::State& state) {
  Scene scene(static_cast<int>(state.range(0)));
  double simulated = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 1000; ++k) {  // one simulated second per iteration
      if (scene.world->steps() % 20 == 0) scene.control();
      scene.world->step();
    }
    simulated += 1.0;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_World)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_LockstepLoop(benchmark::State& state) {
  using namespace rig::clock;
  const int mavs = static_cast<int>(state.range(0));
  Scene scene(mavs);
  SteadyWallClock wall;
  const auto step_ns = static_cast<std::int64_t>(std::llround(scene.world->params().step_s * 1e9));
  SimClock clock(ClockMode::parse("lockstep"), step_ns, wall);
  OutputSchedule schedule;
  schedule.add_device("foot_switches", 20'000'000, 0, 1);
  schedule.add_device("payload_status", 10'000'000, 0, 2);
  const int fc = schedule.add_device("fc_broadcast", 10'000'000, 0, 100);
  LockstepBarrier barrier;
  std::vector<int> ids;
  for (int i = 0; i < mavs; ++i) ids.push_back(barrier.add_participant("mav" + std::to_string(i)));
  ControlLoop loop(clock, schedule, &barrier, {20'000'000, std::chrono::milliseconds(200)});
  loop.step_physics = [&] { scene.world->step(); };
  loop.emit = [&](const DueOutput& o) {
    if (o.device == fc && o.stamp_ns % 20'000'000 == 0) {  // closing broadcast: autonomies reply
      scene.control();
      for (int id : ids) barrier.mark_reply(id, loop.periods());
    }
  };
  double simulated = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 50; ++k) loop.run_period();  // one simulated second
    simulated += 1.0;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["missed_deadlines"] = static_cast<double>(barrier.missed_deadlines());
}
BENCHMARK(BM_LockstepLoop)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
