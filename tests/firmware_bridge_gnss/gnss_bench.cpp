// Throughput of the GNSS codec: encoding an epoch and decoding the mixed stream.
#include <benchmark/benchmark.h>

#include "firmware_bridge/gnss/nmea.hpp"
#include "firmware_bridge/gnss/stream_decoder.hpp"
#include "firmware_bridge/gnss/ubx.hpp"

namespace {

using namespace firmware_bridge::gnss;

GnssFix fix() {
  GnssFix f;
  f.fix_type = FixType::kFix3D;
  f.latitude_deg = 24.4230567;
  f.longitude_deg = 54.4346789;
  f.utc_time_ns = 1'489'838'400'000'000'000LL;
  f.time_valid = true;
  f.satellites_used = 12;
  for (std::uint16_t p = 1; p <= 12; ++p) {
    f.used_prns.push_back(p);
    f.in_view.push_back({p, 40, 120, 38});
  }
  return f;
}

std::vector<std::uint8_t> epoch(const GnssFix& f) {
  std::string s = encode_rmc(f) + encode_vtg(f) + encode_gga(f) + encode_gsa(f);
  for (const auto& g : encode_gsv(f)) s += g;
  std::vector<std::uint8_t> out(s.begin(), s.end());
  const auto u = encode_nav_pvt(nav_pvt_from_fix(f, 18));
  out.insert(out.end(), u.begin(), u.end());
  return out;
}

void BM_EncodeEpoch(benchmark::State& state) {
  const GnssFix f = fix();
  for (auto _ : state) benchmark::DoNotOptimize(epoch(f));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EncodeEpoch);

void BM_DecodeStream(benchmark::State& state) {
  std::vector<std::uint8_t> stream;
  GnssFix f = fix();
  for (int k = 0; k < 100; ++k) {
    f.utc_time_ns += 200'000'000;
    const auto e = epoch(f);
    stream.insert(stream.end(), e.begin(), e.end());
  }
  std::vector<GnssFix> out;
  for (auto _ : state) {
    GnssStreamDecoder d;
    out.clear();
    d.feed(stream, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(stream.size()));
}
BENCHMARK(BM_DecodeStream);

}  // namespace
