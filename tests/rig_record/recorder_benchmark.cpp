// Recorder throughput: JSON messages of a lockstep run (200 bytes) into an
// MCAP file in the build folder, CRC-32 over a 1 MiB chunk, and RunRecording's
// most frequent message (a full FC broadcast, 100 Hz per MAV) formatted and written.
//   build/bench/rig_record_benchmark
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "firmware_bridge/bytes/crc32.hpp"
#include "rig/record/recorder.hpp"
#include "rig/record/run_recording.hpp"

namespace {

using namespace rig::record;
using firmware_bridge::bytes::crc32;

void BM_RecorderWrite200ByteMessages(benchmark::State& state) {
  const auto path = std::filesystem::temp_directory_path() / "rig_record_benchmark.mcap";
  const std::string payload = "{\"p\":\"" + std::string(190, 'x') + "\"}";
  std::uint64_t t_ns = 0;
  {
    Recorder rec(path);
    const ChannelId ch = rec.add_channel("/bench", "B", "{}");
    for (auto _ : state) {
      rec.write(ch, t_ns, t_ns, payload);
      t_ns += 1'000'000;  // 1 kHz: a chunk per 1000 messages
    }
    rec.close();
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(payload.size()));
}
BENCHMARK(BM_RecorderWrite200ByteMessages);

void BM_RunRecordingFcBroadcast(benchmark::State& state) {
  namespace dji = firmware_bridge::dji;
  const auto path = std::filesystem::temp_directory_path() / "rig_record_benchmark_run.mcap";
  dji::FlightData d;
  d.flag = dji::kAllBroadcastItems;
  d.q_ground_body = {0.7071068f, -2.5609353e-08f, -7.895341e-08f, 0.70710677f};
  d.acceleration = {-1.2582714e-05f, 1.5838088e-05f, -0.00010658926f};
  d.velocity.v_ground_m_s = {-1.9865598e-07f, 7.7051475e-08f, -0.0006570636f};
  d.angular_rate_rad_s = {4.390088e-06f, 5.1531547e-06f, -9.632945e-07f};
  d.position = {0.4267976033935676, 0.9490568985545009, 5.2700586f, -7.538954e-05f, 5};
  std::int64_t t_ns = 0;
  {
    RunRecording rec(path, RunRecordingOptions{}, {"mav1"}, false);
    for (auto _ : state) {
      d.time.ticks = static_cast<std::uint32_t>(t_ns / 2'500'000);
      rec.fc_broadcast("mav1", d, t_ns);
      t_ns += 10'000'000;  // 100 Hz
    }
    rec.finish(t_ns);
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RunRecordingFcBroadcast);

void BM_Crc32OneMiB(benchmark::State& state) {
  std::vector<std::uint8_t> bytes(1 << 20);
  std::mt19937_64 rng(1);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  for (auto _ : state) benchmark::DoNotOptimize(crc32(bytes));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(bytes.size()));
}
BENCHMARK(BM_Crc32OneMiB);

}  // namespace
