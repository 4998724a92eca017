// The frame stream end to end over real sockets (TCP and Unix): round trip
// with sequence gaps counted, backpressure that drops the oldest frames for a
// slow reader without stalling the rig, lockstep delivery of every frame,
// reconnect after the rig restarts the camera, and garbage from the wire.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include "firmware_bridge/camera/frame_client.hpp"
#include "firmware_bridge/camera/frame_server.hpp"

namespace firmware_bridge::camera {
namespace {

using namespace std::chrono_literals;
using transport::parse_device_uri;

DeviceUri unix_address(const std::string& tag) {
  return parse_device_uri("unix:/tmp/hilrig-cam-" + std::to_string(::getpid()) + "-" + tag +
                          ".sock");
}
// Port 0 (any free port) is not a valid configured address, so build it directly.
DeviceUri tcp_any() {
  DeviceUri a;
  a.scheme = transport::UriScheme::tcp;
  a.host = "127.0.0.1";
  a.port = 0;
  return a;
}

FrameHeader header(std::uint32_t seq, std::uint32_t w, std::uint32_t h) {
  FrameHeader hd;
  hd.camera_id = 1;
  hd.sequence = seq;
  hd.width = w;
  hd.height = h;
  hd.stride = w;
  hd.timestamp_us = 1000000 + 25000ULL * seq;
  return hd;
}

std::vector<std::uint8_t> image(std::uint32_t size, std::uint32_t seq) {
  std::vector<std::uint8_t> p(size);
  for (std::uint32_t i = 0; i < size; ++i) p[i] = static_cast<std::uint8_t>(i * 31 + seq);
  return p;
}

// Publishes and services until the client is connected (the server accepts lazily).
void wait_connected(FrameServer& server, FrameClient& client) {
  Frame f;
  for (int i = 0; i < 100 && server.reader_count() == 0; ++i) {
    client.next(f, 5ms);
    server.poll(5ms);
  }
  ASSERT_EQ(server.reader_count(), 1u);
}

class StreamOverBoth : public ::testing::TestWithParam<bool> {
 protected:
  DeviceUri address() { return GetParam() ? unix_address("rt") : tcp_any(); }
};

TEST_P(StreamOverBoth, RoundTripCountsSequenceGaps) {
  FrameServer server(address());
  FrameClient client(server.address());
  wait_connected(server, client);
  const std::vector<std::uint32_t> sequences = {0, 1, 2, 3, 4, 7, 8, 9, 12};  // 5, 6, 10, 11 lost
  std::vector<Frame> got;
  for (std::uint32_t s : sequences) {
    server.publish(header(s, 64, 48), image(64 * 48, s));
    Frame f;
    ASSERT_TRUE(client.next(f, 1000ms)) << "frame " << s;
    got.push_back(f);
  }
  ASSERT_EQ(got.size(), sequences.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].header.sequence, sequences[i]);
    EXPECT_EQ(got[i].header.timestamp_us, 1000000 + 25000ULL * sequences[i]);
    EXPECT_EQ(got[i].payload, image(64 * 48, sequences[i]));
  }
  EXPECT_EQ(client.decoder_stats().sequence_gaps, 2u);
  EXPECT_EQ(client.decoder_stats().frames_missed, 4u);
  EXPECT_EQ(server.stats().frames_dropped, 0u);
}

TEST_P(StreamOverBoth, SlowReaderLosesTheOldestFramesWithoutStallingTheRig) {
  FrameServerOptions options;
  options.queue_frames = 2;
  options.send_buffer_bytes = 64 * 1024;
  FrameServer server(address(), options);
  FrameClient client(server.address());
  wait_connected(server, client);
  const std::uint32_t w = 1024, h = 512;  // 512 KB frames
  const int count = 40;
  auto worst = 0us;
  for (int s = 0; s < count; ++s) {
    const auto t0 = std::chrono::steady_clock::now();
    server.publish(header(static_cast<std::uint32_t>(s), w, h),
                   image(w * h, static_cast<std::uint32_t>(s)));
    worst = std::max(worst, std::chrono::duration_cast<std::chrono::microseconds>(
                                std::chrono::steady_clock::now() - t0));
  }
  // The reader did not read at all: publishing never waited for it.
  EXPECT_LT(worst, 200ms) << "publish blocked on a slow reader";
  EXPECT_GT(server.stats().frames_dropped, 20u);
  // Now the reader drains: what it misses is exactly what the rig dropped.
  std::vector<std::uint32_t> got;
  Frame f;
  for (int i = 0; i < 200 && (got.empty() || got.back() != count - 1); ++i) {
    server.poll(1ms);
    if (client.next(f, 20ms)) {
      got.push_back(f.header.sequence);
      EXPECT_EQ(f.payload, image(w * h, f.header.sequence));
    }
  }
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(got.back(), static_cast<std::uint32_t>(count - 1)) << "the newest frame arrives";
  EXPECT_EQ(got.size() + server.stats().frames_dropped, static_cast<std::size_t>(count));
  EXPECT_EQ(client.decoder_stats().frames_missed + got.front(), server.stats().frames_dropped);
  EXPECT_EQ(f.header.sender_dropped, server.stats().frames_dropped)
      << "the reader learns the rig's count";
}

TEST_P(StreamOverBoth, LockstepDeliversEveryFrameToASlowReader) {
  FrameServerOptions options;
  options.mode = DeliveryMode::lockstep;
  options.send_buffer_bytes = 64 * 1024;
  FrameServer server(address(), options);
  FrameClient client(server.address());
  wait_connected(server, client);
  const int count = 20;
  const std::uint32_t w = 1024, h = 512;
  std::atomic<int> received{0};
  std::atomic<bool> in_order{true};
  std::thread reader([&] {
    Frame f;
    FrameClient& c = client;
    for (int i = 0; i < count;) {
      if (!c.next(f, 3000ms)) break;
      if (f.header.sequence != static_cast<std::uint32_t>(i)) in_order = false;
      ++i;
      received = i;
      std::this_thread::sleep_for(2ms);  // slower than the rig
    }
  });
  for (int s = 0; s < count; ++s) {
    EXPECT_TRUE(server.publish(header(static_cast<std::uint32_t>(s), w, h),
                               image(w * h, static_cast<std::uint32_t>(s))));
  }
  reader.join();
  EXPECT_EQ(received.load(), count);
  EXPECT_TRUE(in_order.load());
  EXPECT_EQ(server.stats().frames_dropped, 0u);
  EXPECT_EQ(client.decoder_stats().frames_missed, 0u);
}

TEST_P(StreamOverBoth, ReaderReconnectsAfterTheRigRestartsTheCamera) {
  FrameClientOptions client_options;
  client_options.reconnect_interval = 20ms;
  auto server = std::make_unique<FrameServer>(address());
  const DeviceUri fixed = server->address();  // same port or path after the restart
  FrameClient client(fixed, client_options);
  wait_connected(*server, client);
  Frame f;
  server->publish(header(0, 16, 16), image(256, 0));
  ASSERT_TRUE(client.next(f, 1000ms));

  // Camera drops off the bus: the fault closes everything.
  server->stop();
  EXPECT_FALSE(client.next(f, 100ms));
  EXPECT_FALSE(client.connected());
  EXPECT_EQ(client.stats().disconnects, 1u);
  server->start();
  wait_connected(*server, client);
  server->publish(header(1, 16, 16), image(256, 1));
  ASSERT_TRUE(client.next(f, 1000ms));
  EXPECT_EQ(f.header.sequence, 1u);

  // The rig process restarts the camera: a new server on the same address, sequence from 0.
  server.reset();
  server = std::make_unique<FrameServer>(fixed);
  wait_connected(*server, client);
  server->publish(header(0, 16, 16), image(256, 0));
  ASSERT_TRUE(client.next(f, 1000ms));
  EXPECT_EQ(f.header.sequence, 0u);
  EXPECT_EQ(client.stats().connects, 3u);
  EXPECT_EQ(client.stats().disconnects, 2u);
  EXPECT_EQ(client.decoder_stats().sequence_restarts, 1u);
}

// What the autonomy's lockstep perception relies on: once a lockstep publish
// has returned, a zero-timeout read gets the whole frame (a zero timeout means
// "without waiting", not "without reading").
TEST_P(StreamOverBoth, AfterALockstepPublishAZeroTimeoutReadHasTheFrame) {
  FrameServerOptions options;
  options.mode = DeliveryMode::lockstep;
  FrameServer server(address(), options);
  FrameClient client(server.address());
  wait_connected(server, client);
  Frame f;
  EXPECT_FALSE(client.next(f, 0ms)) << "nothing published yet";
  for (std::uint32_t s = 0; s < 3; ++s) {
    ASSERT_TRUE(server.publish(header(s, 160, 120), image(160 * 120, s)));
    ASSERT_TRUE(client.next(f, 0ms)) << "frame " << s;
    EXPECT_EQ(f.header.sequence, s);
    EXPECT_EQ(f.payload, image(160 * 120, s));
  }
  EXPECT_FALSE(client.next(f, 0ms));
}

INSTANTIATE_TEST_SUITE_P(TcpAndUnix, StreamOverBoth, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& p) {
                           return p.param ? "unix" : "tcp";
                         });

TEST(FrameStream, ServerDrivenByTheTransportEventLoop) {
  // The rig's device servers share one EventLoop: accepting and writing happen in its callbacks.
  transport::EventLoop loop;
  FrameServer server(unix_address("loop"));
  server.attach(loop);
  FrameClient client(server.address());
  Frame f;
  for (int i = 0; i < 100 && server.reader_count() == 0; ++i) {
    client.next(f, 2ms);
    loop.run_once(5ms);
  }
  ASSERT_EQ(server.reader_count(), 1u);
  const std::uint32_t w = 512,
                      h = 512;  // larger than the send buffer: completes over several callbacks
  server.publish(header(0, w, h), image(w * h, 0));
  bool got = false;
  for (int i = 0; i < 200 && !got; ++i) {
    loop.run_once(5ms);
    got = client.next(f, 2ms);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(f.payload, image(w * h, 0));
  EXPECT_EQ(server.queued_frames(), 0u);
  server.detach();
}

TEST(FrameStream, GarbageOnTheWireIsSurvived) {
  // A misbehaving peer: raw bytes, an absurd header, then a good frame.
  FileDescriptor listener = listen_stream(tcp_any());
  const DeviceUri address = bound_address(listener.get(), tcp_any());
  FrameClient client(address);
  Frame f;
  client.next(f, 10ms);  // connects
  FileDescriptor peer;
  for (int i = 0; i < 100 && !peer; ++i) {
    peer = accept_stream(listener.get());
    if (!peer) std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(peer.valid());
  std::vector<std::uint8_t> junk(5000);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<std::uint8_t>(i * 131 + 7);
  FrameHeader absurd = header(9, 8192, 8192);
  absurd.pixel_format = PixelFormat::rgb8;
  absurd.stride = 3 * 8192;
  absurd.payload_size = 3u * 8192u * 8192u;  // 192 MB: over the client's 64 MB limit
  const auto absurd_bytes = encode_header(absurd);
  const auto good = encode_frame(header(10, 16, 16), image(256, 10));
  ASSERT_EQ(write_some(peer.get(), junk).bytes, junk.size());
  ASSERT_EQ(write_some(peer.get(), absurd_bytes).bytes, absurd_bytes.size());
  ASSERT_EQ(write_some(peer.get(), good).bytes, good.size());
  ASSERT_TRUE(client.next(f, 1000ms))
      << "bytes " << client.decoder_stats().bytes << " skipped "
      << client.decoder_stats().skipped_bytes << " bad " << client.decoder_stats().bad_headers
      << " connected " << client.connected();
  EXPECT_EQ(f.header.sequence, 10u);
  EXPECT_EQ(client.decoder_stats().bad_headers, 1u);
  EXPECT_EQ(client.decoder_stats().oversize, 1u);
  EXPECT_GE(client.decoder_stats().skipped_bytes, junk.size());
}

TEST(FrameStream, AbsentCameraTimesOutAndCountsAttempts) {
  FrameClientOptions options;
  options.reconnect_interval = 10ms;
  FrameClient client(unix_address("absent"), options);
  Frame f;
  EXPECT_FALSE(client.next(f, 100ms));
  EXPECT_GE(client.stats().connect_failures, 3u);
  EXPECT_FALSE(client.connected());
}

// Found by fuzz_camera_client: frames that arrived in the same reads as the
// hang-up were thrown away with the partial data. A camera that sends and
// goes away must lose nothing it sent completely.
TEST(FrameClientHangUp, FramesSentBeforeTheHangUpAreDelivered) {
  const DeviceUri address = unix_address("hangup");
  FileDescriptor listener = listen_stream(address);
  FrameClientOptions options;
  options.reconnect_interval = std::chrono::hours(1);
  options.read_chunk_bytes = 64;  // several reads per frame, the last one sees the hang-up
  FrameClient client(address, options);
  Frame f;
  EXPECT_FALSE(client.next(f, std::chrono::milliseconds(0)));  // connects
  FileDescriptor peer = accept_stream(listener.get());
  ASSERT_TRUE(peer);
  std::vector<std::uint8_t> bytes;
  for (std::uint32_t s = 0; s < 3; ++s) {
    FrameHeader h = header(s, 4, 4);
    const auto frame = encode_frame(h, std::vector<std::uint8_t>(16, static_cast<std::uint8_t>(s)));
    bytes.insert(bytes.end(), frame.begin(), frame.end());
  }
  bytes.resize(bytes.size() + 10, 0x48);  // and the start of garbage
  ASSERT_EQ(write_some(peer.get(), bytes).bytes, bytes.size());
  peer.reset();
  for (std::uint32_t s = 0; s < 3; ++s) {
    ASSERT_TRUE(client.next(f, std::chrono::milliseconds(0))) << "frame " << s;
    EXPECT_EQ(f.header.sequence, s);
    EXPECT_EQ(f.payload, std::vector<std::uint8_t>(16, static_cast<std::uint8_t>(s)));
  }
  EXPECT_FALSE(client.next(f, std::chrono::milliseconds(0)));
  EXPECT_FALSE(client.connected());
  EXPECT_EQ(client.stats().disconnects, 1u);
  ::unlink(address.path.c_str());
}

}  // namespace
}  // namespace firmware_bridge::camera
