// Cost of one step of each error model (the rig runs IMU and LIDAR at physics rate).
#include <benchmark/benchmark.h>

#include "rig/sensors/barometer.hpp"
#include "rig/sensors/gnss_error.hpp"
#include "rig/sensors/imu.hpp"
#include "rig/sensors/lidar_lite.hpp"

namespace {

using namespace rig::sensors;

void BM_ImuStep(benchmark::State& state) {
  ImuParams p;
  p.gyro = {3.39e-4, 3.88e-5, 1000.0, 8.7e-3};
  p.accelerometer = {4e-3, 6e-3, 300.0, 0.196};
  ImuModel imu(p, 1);
  const Eigen::Vector3d w(0.1, 0.2, 0.3), f(0.0, 0.0, -9.81);
  for (auto _ : state) benchmark::DoNotOptimize(imu.step(0.001, w, f));
}
BENCHMARK(BM_ImuStep);

void BM_GnssEpoch(benchmark::State& state) {
  GnssAtmosphericError atm({}, 1);
  GnssReceiverModel rx({}, 2);
  const Eigen::Vector3d p(1, 2, 3), v(0, 0, 0);
  for (auto _ : state) {
    atm.step(0.2);
    benchmark::DoNotOptimize(rx.step(0.2, p, v, atm.error_ned_m()));
  }
}
BENCHMARK(BM_GnssEpoch);

void BM_BarometerStep(benchmark::State& state) {
  BarometerModel b({}, 1);
  for (auto _ : state) benchmark::DoNotOptimize(b.step(0.02, 10.0, 10.0, true));
}
BENCHMARK(BM_BarometerStep);

void BM_LidarMeasure(benchmark::State& state) {
  LidarLiteModel l({}, 1);
  l.set_sunlight(true);
  for (auto _ : state) benchmark::DoNotOptimize(l.measure(0.01, 8.0, 8.0));
}
BENCHMARK(BM_LidarMeasure);

}  // namespace
