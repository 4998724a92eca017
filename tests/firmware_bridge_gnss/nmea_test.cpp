// NMEA encoders and reader: a published example sentence, round trips of
// seeded random fixes, fragmented input, bad checksums and garbage.
#include "firmware_bridge/gnss/nmea.hpp"

#include <gtest/gtest.h>

#include <random>

namespace firmware_bridge::gnss {
namespace {

constexpr std::int64_t kS = 1'000'000'000;

std::optional<NmeaSentence> read_one(const std::string& text, NmeaReadStatus* last = nullptr) {
  NmeaSentenceReader r;
  NmeaSentence s;
  for (const char c : text) {
    const auto st = r.push(static_cast<std::uint8_t>(c), s);
    if (last && st != NmeaReadStatus::kNeedMore) *last = st;
    if (st == NmeaReadStatus::kSentence) return s;
  }
  return std::nullopt;
}

GnssFix sample_fix() {
  GnssFix f;
  f.fix_type = FixType::kFix3D;
  f.latitude_deg = 24.4230567;  // Abu Dhabi, the MBZIRC arena
  f.longitude_deg = 54.4346789;
  f.altitude_msl_m = 12.345;
  f.geoid_separation_m = -31.2;
  f.vel_north_m_s = 1.0;
  f.vel_east_m_s = 4.0;
  f.satellites_used = 11;
  f.pdop = 1.6;
  f.hdop = 0.9;
  f.vdop = 1.3;
  f.utc_time_ns = 1489838400 * kS + 400'000'000;
  f.time_valid = true;
  f.used_prns = {2, 5, 7, 9, 13, 15, 18, 20, 24, 28, 30};
  for (std::uint16_t i = 0; i < 6; ++i) {
    f.in_view.push_back({static_cast<std::uint16_t>(2 + 3 * i), static_cast<std::int16_t>(10 * i),
                         static_cast<std::uint16_t>(55 * i), static_cast<std::int16_t>(30 + i)});
  }
  return f;
}

TEST(NmeaChecksum, PublishedExampleSentence) {
  // The GGA example found in every NMEA reference, with its checksum 0x47.
  const std::string body = "GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,";
  EXPECT_EQ(nmea_checksum(body), 0x47);
  EXPECT_EQ(nmea_frame(body), "$" + body + "*47\r\n");
}

TEST(NmeaParse, PublishedExampleGga) {
  const auto s = read_one("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->talker, "GP");
  const auto g = parse_gga(*s);
  ASSERT_TRUE(g);
  EXPECT_EQ(*g->time_of_day_ns, (12 * 3600 + 35 * 60 + 19) * kS);
  EXPECT_NEAR(g->latitude_deg, 48.0 + 7.038 / 60.0, 1e-12);
  EXPECT_NEAR(g->longitude_deg, 11.0 + 31.0 / 60.0, 1e-12);
  EXPECT_EQ(g->quality, 1);
  EXPECT_EQ(g->satellites_used, 8);
  EXPECT_DOUBLE_EQ(*g->hdop, 0.9);
  EXPECT_DOUBLE_EQ(*g->altitude_msl_m, 545.4);
  EXPECT_DOUBLE_EQ(*g->geoid_separation_m, 46.9);
}

TEST(NmeaEncode, GgaFieldsOfAKnownFix) {
  const std::string gga = encode_gga(sample_fix());
  // 24.4230567 deg = 24 deg 25.383402 min; 54.4346789 deg = 54 deg 26.080734 min.
  EXPECT_EQ(gga.substr(0, 62), "$GPGGA,120000.40,2425.3834020,N,05426.0807340,E,1,11,0.90,12.3");
  EXPECT_EQ(gga.substr(gga.size() - 2), "\r\n");
  EXPECT_LE(gga.size(), kNmeaMaxSentenceLength);
}

TEST(NmeaEncode, MinutesThatRoundToSixtyCarryIntoDegrees) {
  GnssFix f = sample_fix();
  f.latitude_deg = -(10.0 + 59.999999996 / 60.0);
  f.longitude_deg = -0.5;
  const auto g = parse_gga(*read_one(encode_gga(f)));
  ASSERT_TRUE(g);
  EXPECT_NE(encode_gga(f).find(",1100.0000000,S,00030.0000000,W,"), std::string::npos)
      << encode_gga(f);
  EXPECT_NEAR(g->latitude_deg, -11.0, 1e-9);
  EXPECT_NEAR(g->longitude_deg, -0.5, 1e-12);
}

TEST(NmeaRoundTrip, SeededRandomFixesKeepSubMillimetrePositions) {
  std::mt19937_64 rng(20170318);
  std::uniform_real_distribution<double> lat(-89.9, 89.9), lon(-179.9, 179.9), v(-20.0, 20.0);
  for (int i = 0; i < 2000; ++i) {
    GnssFix f = sample_fix();
    f.latitude_deg = lat(rng);
    f.longitude_deg = lon(rng);
    f.vel_north_m_s = v(rng);
    f.vel_east_m_s = v(rng);
    const auto g = parse_gga(*read_one(encode_gga(f)));
    const auto r = parse_rmc(*read_one(encode_rmc(f)));
    ASSERT_TRUE(g && r) << i;
    // 1e-7 minutes is 0.19 mm of latitude.
    EXPECT_NEAR(g->latitude_deg, f.latitude_deg, 1e-7 / 60.0 * 0.51);
    EXPECT_NEAR(g->longitude_deg, f.longitude_deg, 1e-7 / 60.0 * 0.51);
    EXPECT_NEAR(r->latitude_deg, f.latitude_deg, 1e-8);
    EXPECT_NEAR(*r->speed_m_s, f.ground_speed_m_s(), 1e-3);
    EXPECT_NEAR(*r->course_deg, f.course_deg(), 0.006);
  }
}

TEST(NmeaRoundTrip, RmcGsaVtgGsv) {
  const GnssFix f = sample_fix();
  const auto r = parse_rmc(*read_one(encode_rmc(f)));
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->valid);
  EXPECT_EQ(r->mode, 'A');
  ASSERT_TRUE(r->date);
  EXPECT_EQ(r->date->year, 2017);
  EXPECT_EQ(r->date->month, 3);
  EXPECT_EQ(r->date->day, 18);
  EXPECT_EQ(*r->time_of_day_ns, 12 * 3600 * kS + 400'000'000);

  const auto a = parse_gsa(*read_one(encode_gsa(f)));
  ASSERT_TRUE(a);
  EXPECT_EQ(a->fix_dimension, 3);
  EXPECT_EQ(a->prns, f.used_prns);
  EXPECT_DOUBLE_EQ(*a->pdop, 1.6);
  EXPECT_DOUBLE_EQ(*a->vdop, 1.3);

  const auto t = parse_vtg(*read_one(encode_vtg(f)));
  ASSERT_TRUE(t);
  EXPECT_NEAR(*t->speed_m_s, std::hypot(1.0, 4.0), 1e-3);
  EXPECT_NEAR(*t->course_deg, 75.96, 0.01);

  const auto gsv = encode_gsv(f);
  ASSERT_EQ(gsv.size(), 2u);  // six satellites, four per sentence
  const auto g2 = parse_gsv(*read_one(gsv[1]));
  ASSERT_TRUE(g2);
  EXPECT_EQ(g2->message_count, 2);
  EXPECT_EQ(g2->message_index, 2);
  EXPECT_EQ(g2->satellites_in_view, 6);
  ASSERT_EQ(g2->satellites.size(), 2u);
  EXPECT_EQ(g2->satellites[1].prn, 17);
  EXPECT_EQ(g2->satellites[1].azimuth_deg, 275);
  EXPECT_EQ(g2->satellites[1].snr_dbhz, 35);
}

TEST(NmeaEncode, NoFixLeavesPositionEmpty) {
  GnssFix f = sample_fix();
  f.fix_type = FixType::kNoFix;
  const auto g = parse_gga(*read_one(encode_gga(f)));
  ASSERT_TRUE(g);
  EXPECT_EQ(g->quality, 0);
  EXPECT_FALSE(g->has_position);
  EXPECT_FALSE(g->altitude_msl_m);
  const auto r = parse_rmc(*read_one(encode_rmc(f)));
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->valid);
  EXPECT_EQ(parse_gsa(*read_one(encode_gsa(f)))->fix_dimension, 1);
}

TEST(NmeaReader, EveryBadChecksumIsReportedAndTheNextSentenceStillReads) {
  std::string s = encode_gga(sample_fix());
  for (std::size_t i = 1; i < s.find('*'); ++i) {
    std::string bad = s;
    bad[i] = bad[i] == '0' ? '1' : '0';
    NmeaReadStatus last = NmeaReadStatus::kNeedMore;
    EXPECT_FALSE(read_one(bad, &last)) << i;
    EXPECT_TRUE(last == NmeaReadStatus::kBadChecksum || last == NmeaReadStatus::kMalformed) << i;
    EXPECT_TRUE(read_one(bad + s)) << i;
  }
}

TEST(NmeaReader, CutSentenceResynchronisesOnDollar) {
  const std::string s = encode_rmc(sample_fix());
  NmeaReadStatus last = NmeaReadStatus::kNeedMore;
  const auto got = read_one(s.substr(0, 30) + s, &last);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->type, "RMC");
}

TEST(NmeaReader, OverlongAndBinaryGarbageAreDroppedWithoutCrashing) {
  NmeaReadStatus last = NmeaReadStatus::kNeedMore;
  EXPECT_FALSE(read_one("$GPGGA," + std::string(500, '1') + "*00\r\n", &last));
  EXPECT_EQ(last, NmeaReadStatus::kMalformed);
  std::mt19937_64 rng(7);
  NmeaSentenceReader r;
  NmeaSentence s;
  int sentences = 0;
  for (int i = 0; i < 200000; ++i) {
    sentences += r.push(static_cast<std::uint8_t>(rng()), s) == NmeaReadStatus::kSentence;
  }
  EXPECT_LT(sentences, 3);  // random bytes essentially never pass the checksum and framing
}

TEST(NmeaParse, FieldsThatAreNotNumbersAreRejected) {
  EXPECT_FALSE(parse_gga(
      *read_one(nmea_frame("GPGGA,12x519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"))));
  EXPECT_FALSE(parse_gga(
      *read_one(nmea_frame("GPGGA,123519,4807.038,Q,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"))));
  EXPECT_FALSE(parse_gga(
      *read_one(nmea_frame("GPGGA,123519,4867.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"))));
  EXPECT_FALSE(parse_gga(*read_one(nmea_frame("GPGGA,123519,4807.038,N"))));
  EXPECT_FALSE(parse_rmc(
      *read_one(nmea_frame("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,991394,,,A"))));
}

}  // namespace
}  // namespace firmware_bridge::gnss
