// The framed-serial reader shared by the GNSS and foot-switch drivers: every
// byte to the decoder, the last frame's time kept, silence after the timeout
// (on a virtual clock), and a port that is absent at attach retried, not thrown.
#include "firmware_bridge/transport/framed_serial_reader.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace firmware_bridge::transport {
namespace {

using namespace std::chrono_literals;

// A decoder of lines: a frame ends at each '\n'.
struct LineDecoder {
  std::vector<std::uint8_t> seen;
  std::size_t decode(std::span<const std::uint8_t> bytes) {
    seen.insert(seen.end(), bytes.begin(), bytes.end());
    std::size_t frames = 0;
    for (const auto b : bytes) frames += b == '\n' ? 1 : 0;
    return frames;
  }
};

std::vector<std::uint8_t> bytes(const std::string& s) {
  return {s.begin(), s.end()};
}

TEST(FramedSerialReader, StampsTheLastFrameAndGoesSilentAfterTheTimeout) {
  LineDecoder d;
  FramedSerialReader reader({.path = "/nonexistent/tty", .baud_rate = 115200}, 0.2,
                            [&](auto b) { return d.decode(b); });
  const Clock::time_point t0{};
  EXPECT_FALSE(reader.receiving(t0));
  EXPECT_FALSE(reader.last_frame_time());
  reader.on_bytes(bytes("$GPGGA,1"), t0);  // a fragment: no frame yet
  EXPECT_FALSE(reader.last_frame_time());
  reader.on_bytes(bytes("23\n$GP"), t0 + 10ms);
  ASSERT_TRUE(reader.last_frame_time());
  EXPECT_EQ(*reader.last_frame_time(), t0 + 10ms);
  EXPECT_TRUE(reader.receiving(t0 + 210ms));  // exactly the timeout
  EXPECT_FALSE(reader.receiving(t0 + 211ms));
  reader.on_bytes(bytes("RMC"), t0 + 300ms);  // bytes without a frame do not count
  EXPECT_FALSE(reader.receiving(t0 + 300ms));
  EXPECT_EQ(d.seen, bytes("$GPGGA,123\n$GPRMC"));
}

TEST(FramedSerialReader, AnAbsentPortIsRetriedNotThrown) {
  LineDecoder d;
  FramedSerialReader reader({.path = "/nonexistent/tty", .baud_rate = 115200}, 0.2,
                            [&](auto b) { return d.decode(b); });
  EventLoop loop;
  EXPECT_NO_THROW(reader.attach(loop));
  loop.run_once(0ms);
  reader.detach();
  EXPECT_EQ(reader.port_stats().bytes_read, 0u);
  EXPECT_THROW(FramedSerialReader({.path = "/dev/null", .baud_rate = 12345}, 0.2,
                                  [&](auto b) { return d.decode(b); }),
               std::invalid_argument);  // not a standard rate
}

}  // namespace
}  // namespace firmware_bridge::transport
