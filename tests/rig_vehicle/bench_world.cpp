// Simulated seconds per wall second of the world with 1 or 4 MAVs (no cameras)
// and the moving landing vehicle, stepped in lockstep as fast as possible, with
// a trivial stand-in controller: 50 Hz setpoints that fly slow circles.
//   build-world/bench/bench_world --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "rig/vehicle/matrice100.hpp"
#include "rig/world/landing_vehicle.hpp"

namespace {

std::string models_dir() {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  return std::string(source ? source : HILRIG_BENCH_SOURCE_DIR) + "/models";
}

void BM_World(benchmark::State& state) {
  const int mavs = static_cast<int>(state.range(0));
  const std::string models = models_dir();
  rig::world::WorldParams wp = rig::world::WorldParams::load_default(models);
  wp.wind.steady_world_m_s = {3.0, 0.0, 0.0};
  wp.wind.gust_std_horizontal_m_s = 1.0;
  const auto mp = rig::vehicle::Matrice100Params::load_default(models);
  rig::world::World world(wp, 1);
  rig::world::LandingVehicle vehicle(
      world, rig::world::ArenaParams::load_named(models, "mbzirc2017").landing_vehicle);
  std::vector<std::unique_ptr<rig::vehicle::Matrice100>> fleet;
  for (int i = 0; i < mavs; ++i) {
    fleet.push_back(std::make_unique<rig::vehicle::Matrice100>(
        world, mp, "mav" + std::to_string(i), Eigen::Vector3d(5.0 * i, -20.0, 0.28), 0.0));
    fleet.back()->flight_controller().take_off();
  }
  world.step_until(10.0);  // all in the air
  double simulated = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 1000; ++k) {  // one simulated second per iteration
      if (world.steps() % 20 == 0) {
        for (auto& m : fleet) {
          rig::vehicle::FlightControllerSetpoint sp;
          sp.horizontal = rig::vehicle::HorizontalMode::kVelocity;
          sp.vertical = rig::vehicle::VerticalMode::kHeight;
          sp.z = 5.0;
          sp.x = 2.0 * std::cos(0.2 * world.time_s());
          sp.y = 2.0 * std::sin(0.2 * world.time_s());
          m->flight_controller().set_setpoint(sp, world.time_s());
        }
      }
      world.step();
    }
    simulated += 1.0;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["mavs"] = mavs;
}
BENCHMARK(BM_World)->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
