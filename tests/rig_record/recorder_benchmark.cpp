// Recorder throughput: JSON messages of a lockstep run (200 bytes) into an
// MCAP file in the build folder, and CRC-32 over a 1 MiB chunk.
//   build/bench/rig_record_benchmark
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "rig/record/crc32.hpp"
#include "rig/record/recorder.hpp"

namespace {

using namespace rig::record;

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

void BM_Crc32OneMiB(benchmark::State& state) {
  std::vector<std::uint8_t> bytes(1 << 20);
  std::mt19937_64 rng(1);
  for (auto& b : bytes) b = static_cast<std::uint8_t>(rng());
  for (auto _ : state) benchmark::DoNotOptimize(crc32(bytes));
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(bytes.size()));
}
BENCHMARK(BM_Crc32OneMiB);

}  // namespace
