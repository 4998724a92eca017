// The line shaper on a virtual clock: exact UART timing, latency and faults.
#include "firmware_bridge/transport/line_shaper.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <numeric>
#include <vector>

namespace firmware_bridge::transport {
namespace {

using namespace std::chrono_literals;
const ShaperClock::time_point t0{};

TEST(LineShaper, ByteTimeIsTenBitTimes) {
  EXPECT_EQ(LineShaper(230400, 1).byte_time(), 43403ns);  // 10 / 230400 s, rounded
  EXPECT_EQ(LineShaper(115200, 1).byte_time(), 86806ns);
  EXPECT_EQ(LineShaper(0, 1).byte_time(), 0ns);
}

TEST(LineShaper, ThrottledLineCarriesBaudOverTenBytesPerSecond) {
  LineShaper line(230400, 1);
  std::vector<std::uint8_t> block(100000, 0x55);
  line.push(block, t0);
  std::vector<std::uint8_t> out(block.size());
  // One second of line time lets 23040 bytes through, whatever the polling pattern.
  std::size_t total = 0;
  for (auto t = t0; t <= t0 + 1s; t += 777us) total += line.pop(t, std::span(out).subspan(total));
  EXPECT_NEAR(static_cast<double>(total), 23040.0, 1.0);
}

TEST(LineShaper, IdleLineSendsAByteOneByteTimeAfterItIsPushed) {
  LineShaper line(230400, 1);
  std::uint8_t b = 1;
  std::array<std::uint8_t, 4> out{};
  line.push(std::span(&b, 1), t0 + 5s);
  EXPECT_EQ(line.pop(t0 + 5s + 43402ns, out), 0u);
  EXPECT_EQ(line.pop(t0 + 5s + 43403ns, out), 1u);
}

TEST(LineShaper, LatencyDelaysEveryByte) {
  LineShaper line(0, 1);
  line.set_faults({.latency = 3ms});
  std::vector<std::uint8_t> data{1, 2, 3};
  std::array<std::uint8_t, 8> out{};
  line.push(data, t0);
  EXPECT_EQ(line.pop(t0 + 2999us, out), 0u);
  ASSERT_EQ(line.pop(t0 + 3ms, out), 3u);
  EXPECT_EQ(out[2], 3);
}

TEST(LineShaper, LossDropsTheConfiguredFraction) {
  LineShaper line(0, 42);
  line.set_faults({.byte_loss_probability = 0.2});
  std::vector<std::uint8_t> data(100000, 7);
  line.push(data, t0);
  const double lost = static_cast<double>(line.stats().bytes_lost);
  // Binomial(1e5, 0.2): sigma = 126 bytes; 5 sigma.
  EXPECT_NEAR(lost, 20000.0, 650.0);
  EXPECT_EQ(line.queued(), data.size() - line.stats().bytes_lost);
}

TEST(LineShaper, CorruptionFlipsExactlyOneBit) {
  LineShaper line(0, 7);
  line.set_faults({.byte_corruption_probability = 1.0});
  std::vector<std::uint8_t> data(1000);
  std::iota(data.begin(), data.end(), 0);
  line.push(data, t0);
  std::vector<std::uint8_t> out(data.size());
  ASSERT_EQ(line.pop(t0, out), data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    EXPECT_EQ(std::popcount(static_cast<unsigned>(out[i] ^ data[i])), 1) << "byte " << i;
  }
}

TEST(LineShaper, SameSeedSameFaults) {
  auto run = [](std::uint64_t seed) {
    LineShaper line(0, seed);
    line.set_faults({.byte_loss_probability = 0.5});
    std::vector<std::uint8_t> data(256);
    std::iota(data.begin(), data.end(), 0);
    line.push(data, t0);
    std::vector<std::uint8_t> out(256);
    out.resize(line.pop(t0, out));
    return out;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(LineShaper, RejectsBadFaultParameters) {
  LineShaper line(0, 1);
  EXPECT_THROW(line.set_faults({.byte_loss_probability = 1.5}), std::invalid_argument);
  EXPECT_THROW(line.set_faults({.latency = -1ns}), std::invalid_argument);
}

}  // namespace
}  // namespace firmware_bridge::transport
