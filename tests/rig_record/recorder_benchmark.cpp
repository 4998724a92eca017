// Recorder throughput: JSON messages of a lockstep run (200 bytes) into an
// MCAP file in the build folder, CRC-32 over a 1 MiB chunk, and RunRecording's
// most frequent message (a full FC broadcast, 100 Hz per MAV) formatted and written,
// and a recorded camera image (--record-cameras): a 1920 x 1200 mono frame scaled
// to a quarter, JPEG-encoded, base64 in its JSON message and written.
//   build/bench/rig_record_benchmark
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "firmware_bridge/bytes/crc32.hpp"
#include "rig/record/foxglove_view.hpp"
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

// A landing camera's frame: smooth shading plus sensor noise (about 3 DN), so the
// JPEG is as large as a rendered field's, not a flat image's.
std::vector<std::uint8_t> camera_like_frame(int w, int h) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 3.0);
  std::vector<std::uint8_t> px(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double v = 110 + 50 * std::sin(x / 37.0) + 40 * std::cos(y / 23.0) + noise(rng);
      px[static_cast<std::size_t>(y) * w + x] =
          static_cast<std::uint8_t>(std::clamp(v, 0.0, 255.0));
    }
  }
  return px;
}

void BM_RecordCameraImageQuarterSize(benchmark::State& state) {
  const auto path = std::filesystem::temp_directory_path() / "rig_record_benchmark_camera.mcap";
  constexpr int w = 1920, h = 1200;
  const auto pixels = camera_like_frame(w, h);
  FoxgloveViewOptions options;  // quarter size, JPEG quality 80 as in models/record
  options.camera_period_ns = 1;
  std::uint64_t t_ns = 0;
  {
    Recorder rec(path);
    std::vector<std::string> topics(1);
    FoxgloveView view(
        rec, topics,
        {MavView{.id = "mav1", .cameras = {CameraView{.name = "bottom", .record_images = true}}}},
        false, options);
    const ImageView image{.width = w, .height = h, .channels = 1, .stride = w, .data = pixels};
    for (auto _ : state) {
      view.camera_frame(t_ns, 0, 0, image);
      t_ns += 200'000'000;  // 5 Hz
    }
    rec.close();
    state.counters["bytes_per_image"] = static_cast<double>(std::filesystem::file_size(path)) /
                                        static_cast<double>(state.iterations());
  }
  std::filesystem::remove(path);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RecordCameraImageQuarterSize)->Unit(benchmark::kMillisecond);

}  // namespace
