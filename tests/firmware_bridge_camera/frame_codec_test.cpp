// Byte-level tests of the frame stream codec: the documented layout, the
// standard CRC-32 check value, fragmented input, garbage, bad CRCs, absurd
// sizes and sequence accounting.
#include "firmware_bridge/camera/frame_codec.hpp"

#include <gtest/gtest.h>

#include <random>

namespace firmware_bridge::camera {
namespace {

FrameHeader header(std::uint32_t seq, std::uint32_t w = 8, std::uint32_t h = 4) {
  FrameHeader hd;
  hd.camera_id = 3;
  hd.pixel_format = PixelFormat::mono8;
  hd.sequence = seq;
  hd.width = w;
  hd.height = h;
  hd.stride = w;
  hd.payload_size = w * h;
  hd.timestamp_us = 0x0102030405060708ULL;
  hd.exposure_us = 5000;
  hd.gain_milli = 1500;
  return hd;
}

std::vector<std::uint8_t> payload(std::uint32_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> p(n);
  for (std::uint32_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(seed + i * 7);
  return p;
}

std::vector<Frame> decode_all(FrameDecoder& d, std::span<const std::uint8_t> bytes,
                              std::size_t chunk) {
  std::vector<Frame> out;
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    d.feed(bytes.subspan(i, std::min(chunk, bytes.size() - i)));
    Frame f;
    while (d.pop(f)) out.push_back(f);
  }
  return out;
}

TEST(Crc32, StandardCheckValue) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}), 0xCBF43926u);
}

TEST(FrameCodec, HeaderLayoutIsTheDocumentedOne) {
  const auto b = encode_header(header(0x11223344));
  EXPECT_EQ(b[0], 'H');
  EXPECT_EQ(b[3], 'S');
  EXPECT_EQ(b[4], 1);      // version
  EXPECT_EQ(b[6], 64);     // header size
  EXPECT_EQ(b[8], 3);      // camera id
  EXPECT_EQ(b[10], 1);     // mono8
  EXPECT_EQ(b[12], 0x44);  // sequence, little-endian
  EXPECT_EQ(b[15], 0x11);
  EXPECT_EQ(b[16], 8);     // width
  EXPECT_EQ(b[28], 32);    // payload size
  EXPECT_EQ(b[32], 0x08);  // timestamp LSB first
  EXPECT_EQ(b[39], 0x01);
  EXPECT_EQ(b[40], 0x88);  // 5000 = 0x1388
  EXPECT_EQ(b[41], 0x13);
  const std::uint32_t crc = b[60] | (b[61] << 8) | (b[62] << 16) | (std::uint32_t{b[63]} << 24);
  EXPECT_EQ(crc, crc32(std::span(b).first(60)));
}

TEST(FrameCodec, RoundTripInAnyFragmentation) {
  std::vector<std::uint8_t> stream;
  for (std::uint32_t s = 0; s < 5; ++s) {
    const auto f = encode_frame(header(s), payload(32, static_cast<std::uint8_t>(s)));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{64}, stream.size()}) {
    FrameDecoder d;
    const auto frames = decode_all(d, stream, chunk);
    ASSERT_EQ(frames.size(), 5u) << "chunk " << chunk;
    for (std::uint32_t s = 0; s < 5; ++s) {
      FrameHeader expected = header(s);
      EXPECT_EQ(frames[s].header, expected);
      EXPECT_EQ(frames[s].payload, payload(32, static_cast<std::uint8_t>(s)));
    }
    EXPECT_EQ(d.stats().skipped_bytes, 0u);
    EXPECT_EQ(d.stats().sequence_gaps, 0u);
  }
}

TEST(FrameCodec, GarbageIsSkippedAndCounted) {
  std::vector<std::uint8_t> stream = {1, 2,   3,   'H', 'R',
                                      9, 'H', 'R', 'F'};  // includes false starts
  const auto f = encode_frame(header(1), payload(32, 1));
  stream.insert(stream.end(), f.begin(), f.end());
  FrameDecoder d;
  const auto frames = decode_all(d, stream, 3);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(d.stats().skipped_bytes, 9u);
}

TEST(FrameCodec, BadCrcDropsThatHeaderAndResynchronises) {
  auto bad = encode_frame(header(1), payload(32, 1));
  bad[20] ^= 0x01;  // height changed, CRC now wrong
  const auto good = encode_frame(header(2), payload(32, 2));
  std::vector<std::uint8_t> stream = bad;
  stream.insert(stream.end(), good.begin(), good.end());
  FrameDecoder d;
  const auto frames = decode_all(d, stream, 5);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].header.sequence, 2u);
  EXPECT_EQ(d.stats().bad_headers, 1u);
}

TEST(FrameCodec, AbsurdSizesAreRejectedWithoutAllocating) {
  FrameDecoder d(1 << 20);
  FrameHeader huge = header(1, 8000, 8000);  // 64 MB: over this decoder's 1 MB limit
  auto bytes = encode_header(huge);
  FrameHeader wide = header(2, 100000, 1);  // beyond the protocol's side limit
  auto bytes2 = encode_header(wide);
  FrameHeader bad_stride = header(3);
  bad_stride.stride = 2;  // below the width
  auto bytes3 = encode_header(bad_stride);
  d.feed(bytes);
  d.feed(bytes2);
  d.feed(bytes3);
  Frame f;
  EXPECT_FALSE(d.pop(f));
  EXPECT_EQ(d.stats().bad_headers, 3u);
  EXPECT_EQ(d.stats().oversize, 1u);
  // Still decodes a good frame afterwards.
  const auto good = encode_frame(header(4), payload(32, 4));
  d.feed(good);
  ASSERT_TRUE(d.pop(f));
  EXPECT_EQ(f.header.sequence, 4u);
}

TEST(FrameCodec, SequenceGapsAndRestartsAreCounted) {
  std::vector<std::uint8_t> stream;
  for (std::uint32_t s : {10u, 11u, 14u, 15u, 20u, 0u, 1u}) {
    const auto f = encode_frame(header(s), payload(32, 0));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  FrameDecoder d;
  EXPECT_EQ(decode_all(d, stream, 100).size(), 7u);
  EXPECT_EQ(d.stats().sequence_gaps, 2u);
  EXPECT_EQ(d.stats().frames_missed, 2u + 4u);
  EXPECT_EQ(d.stats().sequence_restarts, 1u);
}

TEST(FrameCodec, SeededRandomGarbageNeverCrashesNorGrowsWithoutBound) {
  const std::uint64_t seed = 1234;
  std::mt19937_64 rng(seed);
  FrameDecoder d(1 << 16);
  std::vector<std::uint8_t> chunk(4096);
  Frame f;
  int frames = 0;
  for (int round = 0; round < 500; ++round) {
    for (auto& b : chunk) b = static_cast<std::uint8_t>(rng());
    if (round % 50 == 0) {  // sprinkle magics so the header path runs too
      chunk[100] = 'H';
      chunk[101] = 'R';
      chunk[102] = 'F';
      chunk[103] = 'S';
    }
    d.feed(chunk);
    while (d.pop(f)) ++frames;
  }
  EXPECT_EQ(frames, 0) << "seed " << seed;
  EXPECT_GE(d.stats().bad_headers, 10u);
  EXPECT_GT(d.stats().skipped_bytes, 500u * 4000u);
}

}  // namespace
}  // namespace firmware_bridge::camera
