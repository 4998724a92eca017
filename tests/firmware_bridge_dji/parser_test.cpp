// The streaming parser: spec vectors, every split of a frame, back-to-back
// frames, each rejection reason, resynchronisation inside a bad candidate, no
// heap use while parsing, and 10^6 random bytes with embedded frames of which
// every one must come out and nothing else.
#include "firmware_bridge/dji/parser.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "firmware_bridge/dji/aes.hpp"
#include "firmware_bridge/dji/crc.hpp"
#include "firmware_bridge/dji/messages.hpp"

namespace firmware_bridge::dji {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes vec(std::span<const std::uint8_t> s) {
  return {s.begin(), s.end()};
}

struct Collector {
  std::vector<Bytes> wires;
  std::vector<FrameHeader> headers;
  std::vector<Bytes> data;
  void operator()(const FrameView& f) {
    wires.push_back(vec(f.wire));
    headers.push_back(f.header);
    data.push_back(vec(f.data));
  }
};

Bytes version_query_vector() {
  return {0xaa, 0x13, 0x00, 0x02, 0x00, 0x00, 0x00, 0x00, 0x01, 0x00,
          0x01, 0xee, 0x00, 0x00, 0x00, 0x67, 0x1a, 0xcc, 0x54};
}

// A header with the given raw bytes 1-9 and a correct CRC16, for reasons past the CRC.
Bytes header_with(std::uint16_t len_ver, std::uint8_t b3, std::uint8_t b4, std::uint8_t b5 = 0) {
  Bytes h{kSof,
          static_cast<std::uint8_t>(len_ver),
          static_cast<std::uint8_t>(len_ver >> 8),
          b3,
          b4,
          b5,
          0,
          0,
          1,
          0};
  const auto c = crc16(h);
  h.push_back(static_cast<std::uint8_t>(c));
  h.push_back(static_cast<std::uint8_t>(c >> 8));
  return h;
}

TEST(DjiParser, AcceptsTheVersionQueryVector) {
  FrameParser p;
  Collector c;
  const auto v = version_query_vector();
  p.feed(v, c);
  ASSERT_EQ(c.wires.size(), 1U);
  EXPECT_EQ(c.headers[0], (FrameHeader{2, false, Encryption::none, 1}));
  EXPECT_EQ(c.data[0], (Bytes{0, 0, 0}));
  EXPECT_EQ(p.counters().frames, 1U);
  EXPECT_EQ(p.counters().rejected_frames(), 0U);
}

TEST(DjiParser, EverySplitOfTwoFramesGivesBoth) {
  auto stream = version_query_vector();
  const auto second = make_message(FrameHeader{0, false, Encryption::none, 2},
                                   MovementControl{MovementMode{}, 1, 2, 3, 4});
  stream.insert(stream.end(), second.view().begin(), second.view().end());
  for (std::size_t cut1 = 0; cut1 <= stream.size(); ++cut1) {
    for (std::size_t cut2 = cut1; cut2 <= stream.size(); cut2 += 3) {
      FrameParser p;
      Collector c;
      const std::span<const std::uint8_t> s(stream);
      p.feed(s.first(cut1), c);
      p.feed(s.subspan(cut1, cut2 - cut1), c);
      p.feed(s.subspan(cut2), c);
      ASSERT_EQ(c.wires.size(), 2U) << cut1 << "," << cut2;
      EXPECT_EQ(c.wires[1], vec(second.view()));
    }
  }
}

TEST(DjiParser, ByteByByteBackToBack) {
  Bytes stream;
  for (int i = 0; i < 50; ++i) {
    const auto f = make_message(FrameHeader{static_cast<std::uint8_t>(i % 32), false,
                                            Encryption::none, static_cast<std::uint16_t>(i)},
                                TaskRequest{static_cast<std::uint8_t>(i), TaskCommand::land});
    stream.insert(stream.end(), f.view().begin(), f.view().end());
  }
  FrameParser p;
  Collector c;
  for (const auto b : stream) p.feed(std::span<const std::uint8_t>(&b, 1), c);
  ASSERT_EQ(c.headers.size(), 50U);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(c.headers[static_cast<std::size_t>(i)].seq, i);
  EXPECT_EQ(p.counters().rejected_frames() + p.counters().of(Rejection::garbage_byte), 0U);
}

TEST(DjiParser, GarbageIsCountedAndSkipped) {
  Bytes stream{0x00, 0x11, 0x22};
  const auto v = version_query_vector();
  stream.insert(stream.end(), v.begin(), v.end());
  FrameParser p;
  Collector c;
  p.feed(stream, c);
  EXPECT_EQ(c.wires.size(), 1U);
  EXPECT_EQ(p.counters().of(Rejection::garbage_byte), 3U);
}

struct ReasonCase {
  const char* name;
  Bytes bytes;
  Rejection reason;
};

TEST(DjiParser, EachRejectionReasonIsCounted) {
  auto bad_body = version_query_vector();
  bad_body[13] ^= 0x01;
  auto bad_header = version_query_vector();
  bad_header[8] ^= 0x01;
  const auto vq = version_query_vector();
  Bytes bad_version = header_with(static_cast<std::uint16_t>(19 | (1 << 10)), 0x02, 0);
  Bytes bad_reserved = header_with(19, 0x42, 0);
  Bytes bad_reserved2 = header_with(19, 0x02, 0, 0x01);
  Bytes bad_length = header_with(14, 0x02, 0);
  Bytes bad_enc = header_with(32, 0x02, 2 << 5);
  Bytes bad_enc_len = header_with(19, 0x02, (1 << 5) | 13);
  Bytes bad_pad_plain = header_with(19, 0x02, 1);
  Bytes bad_pad_aes = header_with(32, 0x02, (1 << 5) | 17);
  const std::vector<ReasonCase> cases{
      {"body crc", bad_body, Rejection::bad_body_crc},
      {"header crc", bad_header, Rejection::bad_header_crc},
      {"version", bad_version, Rejection::bad_version},
      {"reserved bits", bad_reserved, Rejection::bad_reserved},
      {"reserved byte", bad_reserved2, Rejection::bad_reserved},
      {"length 14", bad_length, Rejection::bad_length},
      {"enc 2", bad_enc, Rejection::bad_encryption},
      {"aes not block aligned", bad_enc_len, Rejection::bad_encryption},
      {"padding on plaintext", bad_pad_plain, Rejection::bad_padding},
      {"padding 17", bad_pad_aes, Rejection::bad_padding},
  };
  for (const auto& k : cases) {
    FrameParser p;
    Collector c;
    Bytes stream = k.bytes;
    stream.insert(stream.end(), vq.begin(), vq.end());  // must still be found after it
    p.feed(stream, c);
    EXPECT_EQ(p.counters().of(k.reason), 1U) << k.name;
    EXPECT_EQ(p.counters().rejected_frames(), 1U) << k.name;
    ASSERT_EQ(c.wires.size(), 1U) << k.name;
    EXPECT_EQ(c.wires[0], vq) << k.name;
  }
}

TEST(DjiParser, OversizeAgainstTheConfiguredLimit) {
  FrameParser p(64);
  Collector c;
  std::vector<std::uint8_t> data(100, 0x33);
  const auto big = make_frame(FrameHeader{}, data);
  p.feed(big.view(), c);
  EXPECT_TRUE(c.wires.empty());
  EXPECT_EQ(p.counters().of(Rejection::oversize_length), 1U);
}

TEST(DjiParser, FindsAFrameHiddenInsideABadCandidate) {
  // An intact-looking header promising 300 bytes, then a real frame, then garbage:
  // the body CRC fails and the rescan must find the real frame inside.
  Bytes stream = header_with(300, 0x02, 0);
  const auto real = version_query_vector();
  stream.insert(stream.end(), real.begin(), real.end());
  stream.resize(stream.size() + 300, 0x5A);
  FrameParser p;
  Collector c;
  p.feed(stream, c);
  ASSERT_EQ(c.wires.size(), 1U);
  EXPECT_EQ(c.wires[0], real);
  EXPECT_EQ(p.counters().of(Rejection::bad_body_crc), 1U);
}

TEST(DjiParser, DecryptsWithTheInstalledKeyAndCountsFramesWithout) {
  const auto key =
      parse_app_key("603deb1015ca71be2b73aef0857d77811f352c073b6108d72d9810a30914dff4");
  AesEcb aes(*key);
  const auto f = make_message(FrameHeader{4, false, Encryption::aes, 77},
                              ActivateRequest{12345, 2, 0x03010A00, {}}, &aes);
  FrameParser without;
  Collector c0;
  without.feed(f.view(), c0);
  EXPECT_TRUE(c0.wires.empty());
  EXPECT_EQ(without.counters().of(Rejection::no_key), 1U);

  FrameParser with;
  with.set_cipher(&aes);
  Collector c1;
  with.feed(f.view(), c1);
  ASSERT_EQ(c1.data.size(), 1U);
  EXPECT_EQ(c1.headers[0].encryption, Encryption::aes);
  ASSERT_EQ(c1.data[0].size(), 46U) << "set, id and 44 payload bytes; padding dropped";
  const auto m = ActivateRequest::decode(std::span<const std::uint8_t>(c1.data[0]).subspan(2));
  ASSERT_TRUE(m);
  EXPECT_EQ(m->app_id, 12345U);
}

TEST(DjiParser, DoesNotAllocateWhileParsing) {
  Bytes stream;
  std::mt19937_64 rng(7);
  for (int i = 0; i < 200; ++i) {
    stream.push_back(static_cast<std::uint8_t>(rng()));
    FlightData fd;
    fd.flag = kAllBroadcastItems;
    const auto f = make_message(FrameHeader{}, fd);
    stream.insert(stream.end(), f.view().begin(), f.view().end());
  }
  FrameParser p;
  std::size_t frames = 0;
  testing_alloc::reset();
  testing_alloc::counting(true);
  for (std::size_t i = 0; i < stream.size(); i += 5) {
    p.feed(std::span<const std::uint8_t>(stream).subspan(
               i, std::min<std::size_t>(5, stream.size() - i)),
           [&](const FrameView&) { ++frames; });
  }
  testing_alloc::counting(false);
  EXPECT_EQ(testing_alloc::count(), 0);
  EXPECT_EQ(frames, 200U);
}

// 10^6 random bytes with valid frames of random kinds embedded at random
// places, fed in random chunks: every embedded frame comes out, in order, and
// nothing else does. Seed and size can be overridden from the environment.
TEST(DjiParser, RandomStreamWithEmbeddedFrames) {
  const char* seed_env = std::getenv("DJI_PARSER_SEED");
  const std::uint64_t seed = seed_env ? std::strtoull(seed_env, nullptr, 10) : 20170317;
  const std::size_t total = 1'000'000;
  std::mt19937_64 rng(seed);
  const auto key = parse_app_key(std::string(64, '7'));
  AesEcb aes(*key);

  Bytes stream;
  stream.reserve(total + 2000);
  std::vector<Bytes> embedded;
  while (stream.size() < total) {
    const std::size_t gap = rng() % 400;
    for (std::size_t i = 0; i < gap; ++i) {
      // Garbage rich in SOF bytes to stress resynchronisation.
      stream.push_back(rng() % 16 == 0 ? kSof : static_cast<std::uint8_t>(rng()));
    }
    FrameHeader h{static_cast<std::uint8_t>(rng() % 32), rng() % 4 == 0,
                  rng() % 3 == 0 ? Encryption::aes : Encryption::none,
                  static_cast<std::uint16_t>(rng())};
    Bytes data(rng() % 200);
    for (auto& b : data) b = rng() % 8 == 0 ? kSof : static_cast<std::uint8_t>(rng());
    if (h.encryption == Encryption::aes && data.empty()) data.push_back(1);
    const auto f = make_frame(h, data, &aes);
    ASSERT_GT(f.size, 0U);
    stream.insert(stream.end(), f.view().begin(), f.view().end());
    embedded.push_back(vec(f.view()));
  }

  FrameParser p;
  p.set_cipher(&aes);
  Collector c;
  for (std::size_t i = 0; i < stream.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 300, stream.size() - i);
    p.feed(std::span<const std::uint8_t>(stream).subspan(i, n), c);
    i += n;
  }
  ASSERT_EQ(c.wires.size(), embedded.size()) << "seed " << seed;
  for (std::size_t i = 0; i < embedded.size(); ++i) ASSERT_EQ(c.wires[i], embedded[i]) << i;
  EXPECT_EQ(p.counters().bytes, stream.size());
  EXPECT_GT(p.counters().of(Rejection::bad_header_crc), 0U) << "the garbage had false SOFs";
}

}  // namespace
}  // namespace firmware_bridge::dji
