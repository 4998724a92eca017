// bench_dji: DJI OPEN codec costs.
//   build-dji/bench/bench_dji --benchmark_min_time=0.5
// ParserThroughput reports MB/s over a stream of full broadcasts mixed with
// garbage; EncodeFullBroadcast is the cost of one 02:00 frame with all items.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "firmware_bridge/dji/aes.hpp"
#include "firmware_bridge/dji/messages.hpp"
#include "firmware_bridge/dji/parser.hpp"

namespace dji = firmware_bridge::dji;

namespace {

dji::FlightData full_broadcast() {
  dji::FlightData fd;
  fd.flag = dji::kAllBroadcastItems;
  fd.time.ticks = 123456;
  fd.q_ground_body = {0.99F, 0.01F, 0.02F, 0.1F};
  fd.position = {0.4, 0.9, 12.5F, 3.2F, 5};
  fd.flight_status = 3;
  fd.battery_pct = 87;
  return fd;
}

void ParserThroughput(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::vector<std::uint8_t> stream;
  const auto frame = dji::make_message(dji::FrameHeader{}, full_broadcast());
  while (stream.size() < (1U << 20)) {
    stream.insert(stream.end(), frame.view().begin(), frame.view().end());
    for (int i = 0; i < 8; ++i) stream.push_back(static_cast<std::uint8_t>(rng()));
  }
  const auto chunk = static_cast<std::size_t>(state.range(0));
  dji::FrameParser parser;
  std::size_t frames = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < stream.size(); i += chunk) {
      parser.feed(
          std::span<const std::uint8_t>(stream).subspan(i, std::min(chunk, stream.size() - i)),
          [&](const dji::FrameView& f) { frames += f.data.size() > 0; });
    }
  }
  benchmark::DoNotOptimize(frames);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(ParserThroughput)->Arg(1)->Arg(64)->Arg(4096);

void ParserThroughputRandom(benchmark::State& state) {
  std::mt19937_64 rng(2);
  std::vector<std::uint8_t> stream(1U << 20);
  for (auto& b : stream) b = static_cast<std::uint8_t>(rng());
  dji::FrameParser parser;
  std::size_t frames = 0;
  for (auto _ : state) {
    parser.feed(stream, [&](const dji::FrameView&) { ++frames; });
  }
  benchmark::DoNotOptimize(frames);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * stream.size()));
}
BENCHMARK(ParserThroughputRandom);

void EncodeFullBroadcast(benchmark::State& state) {
  const auto fd = full_broadcast();
  dji::FrameBytes out;
  std::uint16_t seq = 0;
  for (auto _ : state) {
    const auto p = dji::encode_payload(fd);
    out.size = dji::encode_command(dji::FrameHeader{0, false, dji::Encryption::none, seq++},
                                   fd.kSet, fd.kId, p.view(), out.bytes);
    benchmark::DoNotOptimize(out.bytes.data());
  }
  state.SetLabel(std::to_string(out.size) + " bytes");
}
BENCHMARK(EncodeFullBroadcast);

void EncodeFullBroadcastAes(benchmark::State& state) {
  const auto fd = full_broadcast();
  dji::AesEcb aes(*dji::parse_app_key(std::string(64, 'a')));
  dji::FrameBytes out;
  for (auto _ : state) {
    const auto p = dji::encode_payload(fd);
    out.size = dji::encode_command(dji::FrameHeader{0, false, dji::Encryption::aes, 1}, fd.kSet,
                                   fd.kId, p.view(), out.bytes, &aes);
    benchmark::DoNotOptimize(out.bytes.data());
  }
}
BENCHMARK(EncodeFullBroadcastAes);

}  // namespace
