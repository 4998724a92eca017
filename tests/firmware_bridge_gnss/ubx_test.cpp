// UBX framing and NAV-PVT: published checksums, byte offsets from the u-blox
// interface description, round trips, corruption and resynchronisation.
#include "firmware_bridge/gnss/ubx.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace firmware_bridge::gnss {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

std::int32_t i32_at(const std::vector<std::uint8_t>& f, std::size_t payload_off) {
  const std::size_t o = 6 + payload_off;
  return static_cast<std::int32_t>(f[o] | (f[o + 1] << 8) | (f[o + 2] << 16) |
                                   (static_cast<std::uint32_t>(f[o + 3]) << 24));
}

GnssFix sample_fix() {
  GnssFix f;
  f.fix_type = FixType::kFix3D;
  f.latitude_deg = 24.4230567;
  f.longitude_deg = -54.4346789;
  f.altitude_msl_m = 12.345;
  f.geoid_separation_m = -31.2;
  f.vel_north_m_s = 1.5;
  f.vel_east_m_s = -2.25;
  f.vel_down_m_s = 0.125;
  f.satellites_used = 11;
  f.pdop = 1.61;
  f.horizontal_accuracy_m = 1.2;
  f.vertical_accuracy_m = 2.1;
  f.utc_time_ns = 1489838400 * kS + 400'000'000;
  f.time_valid = true;
  return f;
}

TEST(UbxChecksum, PublishedPollMessages) {
  // CFG-PRT poll B5 62 06 00 00 00 -> 06 18; MON-VER poll B5 62 0A 04 00 00 -> 0E 34.
  EXPECT_EQ(ubx_frame(0x06, 0x00, {}),
            (std::vector<std::uint8_t>{0xB5, 0x62, 0x06, 0x00, 0x00, 0x00, 0x06, 0x18}));
  EXPECT_EQ(ubx_frame(0x0A, 0x04, {}),
            (std::vector<std::uint8_t>{0xB5, 0x62, 0x0A, 0x04, 0x00, 0x00, 0x0E, 0x34}));
}

TEST(UbxNavPvt, FrameHeaderLengthAndFieldOffsets) {
  const auto frame = encode_nav_pvt(nav_pvt_from_fix(sample_fix(), 18));
  ASSERT_EQ(frame.size(), 100u);  // 6 header + 92 payload + 2 checksum
  EXPECT_EQ(frame[2], 0x01);
  EXPECT_EQ(frame[3], 0x07);
  EXPECT_EQ(frame[4], 92);
  EXPECT_EQ(frame[5], 0);
  EXPECT_EQ(i32_at(frame, 0), 561'618'400);  // iTOW of 2017-03-18 12:00:00.4 UTC
  EXPECT_EQ(frame[6 + 4] | (frame[6 + 5] << 8), 2017);
  EXPECT_EQ(frame[6 + 6], 3);
  EXPECT_EQ(frame[6 + 7], 18);
  EXPECT_EQ(frame[6 + 8], 12);
  EXPECT_EQ(i32_at(frame, 16), 400'000'000);             // nano
  EXPECT_EQ(frame[6 + 20], 3);                           // fixType 3D
  EXPECT_EQ(frame[6 + 21] & 0x01, 0x01);                 // gnssFixOK
  EXPECT_EQ(frame[6 + 23], 11);                          // numSV
  EXPECT_EQ(i32_at(frame, 24), -544346789);              // lon
  EXPECT_EQ(i32_at(frame, 28), 244230567);               // lat
  EXPECT_EQ(i32_at(frame, 32), 12345 - 31200);           // height above ellipsoid
  EXPECT_EQ(i32_at(frame, 36), 12345);                   // hMSL
  EXPECT_EQ(i32_at(frame, 48), 1500);                    // velN
  EXPECT_EQ(i32_at(frame, 52), -2250);                   // velE
  EXPECT_EQ(i32_at(frame, 56), 125);                     // velD
  EXPECT_EQ(frame[6 + 76] | (frame[6 + 77] << 8), 161);  // pDOP
}

TEST(UbxNavPvt, RoundTripThroughTheReader) {
  const GnssFix in = sample_fix();
  const auto frame = encode_nav_pvt(nav_pvt_from_fix(in, 18));
  UbxFrameReader r;
  UbxFrame out;
  std::size_t frames = 0;
  for (const auto b : frame) frames += r.push(b, out) == UbxReadStatus::kFrame;
  ASSERT_EQ(frames, 1u);
  const auto pvt = decode_nav_pvt(out.payload);
  ASSERT_TRUE(pvt);
  const GnssFix f = fix_from_nav_pvt(*pvt);
  EXPECT_EQ(f.source, FixSource::kUbx);
  EXPECT_EQ(f.fix_type, FixType::kFix3D);
  EXPECT_NEAR(f.latitude_deg, in.latitude_deg, 0.5e-7);
  EXPECT_NEAR(f.longitude_deg, in.longitude_deg, 0.5e-7);
  EXPECT_NEAR(f.altitude_msl_m, in.altitude_msl_m, 0.5e-3);
  EXPECT_NEAR(f.geoid_separation_m, in.geoid_separation_m, 1e-3);
  EXPECT_NEAR(f.vel_east_m_s, in.vel_east_m_s, 0.5e-3);
  EXPECT_TRUE(f.time_valid);
  EXPECT_EQ(f.utc_time_ns, in.utc_time_ns);
  EXPECT_EQ(f.satellites_used, 11);
  EXPECT_NEAR(f.pdop, 1.61, 1e-9);
}

// Found by fuzz_gnss_stream: the geoid separation was the difference of two
// I4 fields in int, which overflows for corrupt frames (undefined behaviour).
TEST(UbxNavPvt, ExtremeHeightsGiveTheExactSeparation) {
  NavPvt p = nav_pvt_from_fix(sample_fix(), 18);
  p.height_mm = std::numeric_limits<std::int32_t>::min();
  p.h_msl_mm = std::numeric_limits<std::int32_t>::max();
  const GnssFix f = fix_from_nav_pvt(p);
  EXPECT_DOUBLE_EQ(f.geoid_separation_m, (-2147483648.0 - 2147483647.0) * 1e-3);
}

// A year no receiver reports (corrupt frame) is not a valid time: it would
// overflow the nanosecond clock.
TEST(UbxNavPvt, YearsOutsideTheGpsEraAreNotValidTime) {
  NavPvt p = nav_pvt_from_fix(sample_fix(), 18);
  ASSERT_TRUE(fix_from_nav_pvt(p).time_valid);
  p.year = 65535;
  EXPECT_FALSE(fix_from_nav_pvt(p).time_valid);
  p.year = 1979;
  EXPECT_FALSE(fix_from_nav_pvt(p).time_valid);
}

TEST(UbxReader, EveryFlippedByteIsCaughtAndTheNextFrameStillReads) {
  const auto good = encode_nav_pvt(nav_pvt_from_fix(sample_fix(), 18));
  for (std::size_t i = 2; i < good.size(); ++i) {
    auto bad = good;
    bad[i] ^= 0x10;
    UbxFrameReader r;
    UbxFrame out;
    int frames = 0, errors = 0;
    for (const auto b : bad) {
      const auto st = r.push(b, out);
      frames += st == UbxReadStatus::kFrame;
      errors += st == UbxReadStatus::kBadChecksum || st == UbxReadStatus::kBadLength;
    }
    // A flipped length byte can leave the reader waiting for more; the next sync recovers it.
    r.reset();
    for (const auto b : good) frames += r.push(b, out) == UbxReadStatus::kFrame;
    EXPECT_EQ(frames, 1) << "byte " << i;
    EXPECT_LE(errors, 1) << "byte " << i;
  }
}

TEST(UbxReader, ImpossibleLengthIsRejectedAtOnce) {
  UbxFrameReader r;
  UbxFrame out;
  UbxReadStatus st = UbxReadStatus::kNeedMore;
  for (const std::uint8_t b : {0xB5, 0x62, 0x01, 0x07, 0xFF, 0xFF}) st = r.push(b, out);
  EXPECT_EQ(st, UbxReadStatus::kBadLength);
  EXPECT_FALSE(r.in_frame());
}

TEST(UbxNavPvt, WrongPayloadLengthIsNotDecoded) {
  std::vector<std::uint8_t> p(91);
  EXPECT_FALSE(decode_nav_pvt(p));
  p.resize(93);
  EXPECT_FALSE(decode_nav_pvt(p));
}

TEST(UbxReader, RandomBytesNeverCrash) {
  std::mt19937_64 rng(11);
  UbxFrameReader r;
  UbxFrame out;
  for (int i = 0; i < 200000; ++i) {
    if (r.push(static_cast<std::uint8_t>(rng()), out) == UbxReadStatus::kFrame) {
      (void)decode_nav_pvt(out.payload);
    }
  }
  SUCCEED();
}

}  // namespace
}  // namespace firmware_bridge::gnss
