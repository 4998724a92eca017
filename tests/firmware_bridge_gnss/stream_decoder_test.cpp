// The mixed NMEA + UBX stream of one receiver, decoded into fixes.
#include "firmware_bridge/gnss/stream_decoder.hpp"

#include <gtest/gtest.h>

#include <random>

namespace firmware_bridge::gnss {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

GnssFix fix_at(int epoch) {
  GnssFix f;
  f.fix_type = FixType::kFix3D;
  f.latitude_deg = 24.4230567 + epoch * 1e-6;
  f.longitude_deg = 54.4346789;
  f.altitude_msl_m = 10.0 + epoch;
  f.vel_north_m_s = 3.0;
  f.satellites_used = 9;
  f.pdop = 1.5;
  f.hdop = 0.8;
  f.vdop = 1.2;
  f.utc_time_ns = 1489838400 * kS + epoch * 200'000'000LL;
  f.time_valid = true;
  f.used_prns = {1, 4, 6};
  f.in_view = {{1, 40, 100, 38}, {4, 20, 200, 31}, {6, 60, 300, 44}};
  return f;
}

std::string nmea_epoch(const GnssFix& f) {
  std::string s = encode_rmc(f) + encode_vtg(f) + encode_gga(f) + encode_gsa(f);
  for (const auto& g : encode_gsv(f)) s += g;
  return s;
}

std::vector<std::uint8_t> bytes(const std::string& s) {
  return {s.begin(), s.end()};
}

TEST(GnssStreamDecoder, NmeaEpochGivesOneCompleteFix) {
  GnssStreamDecoder d;
  std::vector<GnssFix> out;
  d.feed(bytes(nmea_epoch(fix_at(0))), out);
  ASSERT_EQ(out.size(), 1u);
  const GnssFix& f = out[0];
  EXPECT_EQ(f.source, FixSource::kNmea);
  EXPECT_EQ(f.fix_type, FixType::kFix3D);
  EXPECT_NEAR(f.latitude_deg, 24.4230567, 1e-9);
  EXPECT_DOUBLE_EQ(f.altitude_msl_m, 10.0);
  EXPECT_TRUE(f.time_valid);
  EXPECT_EQ(f.utc_time_ns, 1489838400 * kS);
  EXPECT_NEAR(f.vel_north_m_s, 3.0, 1e-3);
  EXPECT_NEAR(f.vel_east_m_s, 0.0, 1e-3);
  EXPECT_DOUBLE_EQ(f.vdop, 1.2);
  EXPECT_EQ(f.used_prns, (std::vector<std::uint16_t>{1, 4, 6}));
  EXPECT_EQ(d.counters().bad(), 0u);
}

TEST(GnssStreamDecoder, InterleavedUbxAndNmeaFedInRandomChunks) {
  std::vector<std::uint8_t> stream;
  for (int e = 0; e < 50; ++e) {
    const auto n = bytes(nmea_epoch(fix_at(e)));
    const auto u = encode_nav_pvt(nav_pvt_from_fix(fix_at(e), 18));
    stream.insert(stream.end(), n.begin(), n.end());
    stream.insert(stream.end(), u.begin(), u.end());
  }
  std::mt19937_64 rng(3);
  GnssStreamDecoder d;
  std::vector<GnssFix> out;
  for (std::size_t i = 0; i < stream.size();) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 40, stream.size() - i);
    d.feed(std::span(stream).subspan(i, n), out);
    i += n;
  }
  ASSERT_EQ(out.size(), 100u);
  for (int e = 0; e < 50; ++e) {
    EXPECT_EQ(out[2 * e].source, FixSource::kNmea);
    EXPECT_EQ(out[2 * e + 1].source, FixSource::kUbx);
    EXPECT_EQ(out[2 * e].utc_time_ns, fix_at(e).utc_time_ns);
    EXPECT_EQ(out[2 * e + 1].utc_time_ns, fix_at(e).utc_time_ns);
    EXPECT_NEAR(out[2 * e + 1].latitude_deg, fix_at(e).latitude_deg, 1e-7);
  }
  EXPECT_EQ(d.counters().bad(), 0u);
  EXPECT_EQ(d.counters().stray_bytes, 0u);
  EXPECT_EQ(d.counters().ubx_frames, 50u);
}

TEST(GnssStreamDecoder, CorruptSentencesAreCountedAndTheEpochStillCompletesLater) {
  std::string s = nmea_epoch(fix_at(0));
  s[s.find("GGA") + 10] ^= 0x01;  // breaks the GGA checksum
  s += nmea_epoch(fix_at(1));
  GnssStreamDecoder d;
  std::vector<GnssFix> out;
  d.feed(bytes(s), out);
  EXPECT_EQ(d.counters().nmea_bad_checksum, 1u);
  ASSERT_EQ(out.size(), 1u);  // epoch 0 has no GGA, so no fix from it
  EXPECT_EQ(out[0].utc_time_ns, fix_at(1).utc_time_ns);
}

TEST(GnssStreamDecoder, GgaOnlyReceiverStillYieldsFixesOneEpochLate) {
  GnssStreamDecoder d;
  std::vector<GnssFix> out;
  for (int e = 0; e < 3; ++e) d.feed(bytes(encode_gga(fix_at(e))), out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[0].time_valid);  // GGA has no date
  EXPECT_EQ(d.flush(out), 1u);
  EXPECT_NEAR(out[2].altitude_msl_m, 12.0, 1e-9);
}

TEST(GnssStreamDecoder, GarbageBetweenMessagesIsCountedNotFatal) {
  std::mt19937_64 rng(5);
  std::vector<std::uint8_t> stream;
  for (int e = 0; e < 20; ++e) {
    for (int i = 0; i < 64; ++i) stream.push_back(static_cast<std::uint8_t>(rng()));
    stream.push_back('\n');  // ends any sentence the garbage opened
    const auto u = encode_nav_pvt(nav_pvt_from_fix(fix_at(e), 18));
    stream.insert(stream.end(), u.begin(), u.end());
  }
  GnssStreamDecoder d;
  std::vector<GnssFix> out;
  d.feed(stream, out);
  std::size_t ubx = 0;
  for (const auto& f : out) ubx += f.source == FixSource::kUbx;
  // Garbage can swallow a following frame when it fakes a sync and a long length; most survive.
  EXPECT_GE(ubx, 15u);
  EXPECT_GT(d.counters().stray_bytes, 0u);
}

}  // namespace
}  // namespace firmware_bridge::gnss
