// Typed messages: the mode byte against the spec's bit table and the SDK
// samples' modes, the full broadcast size, the version name as the SDK reads
// it, exact-length checks, and a seeded random round trip of every type
// through a whole frame and the parser.
#include "firmware_bridge/dji/messages.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <vector>

#include "firmware_bridge/dji/parser.hpp"

namespace firmware_bridge::dji {
namespace {

TEST(DjiMessages, ModeBytesOfTheSdkSamples) {
  const auto m91 = MovementMode::from_byte(0x91);
  ASSERT_TRUE(m91);
  EXPECT_EQ(m91->horizontal, HorizontalMode::position_offset_m);
  EXPECT_EQ(m91->vertical, VerticalMode::height_m);
  EXPECT_EQ(m91->yaw, YawMode::angle_deg);
  EXPECT_EQ(m91->frame, HorizontalFrame::ground);
  EXPECT_TRUE(m91->stable);
  const auto m48 = MovementMode::from_byte(0x48);
  ASSERT_TRUE(m48);
  EXPECT_EQ(m48->horizontal, HorizontalMode::velocity_m_s);
  EXPECT_EQ(m48->vertical, VerticalMode::velocity_m_s);
  EXPECT_EQ(m48->yaw, YawMode::rate_deg_s);
  EXPECT_FALSE(m48->stable);
  const auto m12 = MovementMode::from_byte(0x12);
  ASSERT_TRUE(m12);
  EXPECT_EQ(m12->horizontal, HorizontalMode::angle_deg);
  EXPECT_EQ(m12->vertical, VerticalMode::height_m);
  EXPECT_EQ(m12->frame, HorizontalFrame::body);
  // The paper's MPC mode: roll/pitch angle, climb rate, yaw rate, body frame.
  MovementMode mpc{HorizontalMode::angle_deg, VerticalMode::velocity_m_s, YawMode::rate_deg_s,
                   HorizontalFrame::body, false};
  EXPECT_EQ(mpc.to_byte(), 0x0A);
}

TEST(DjiMessages, EveryValidModeByteRoundTripsAndReservedOnesAreRefused) {
  int valid = 0;
  for (int b = 0; b < 256; ++b) {
    const auto m = MovementMode::from_byte(static_cast<std::uint8_t>(b));
    const bool reserved = (b >> 6) == 3 || ((b >> 4) & 3) == 3 || ((b >> 1) & 3) > 1;
    EXPECT_EQ(m.has_value(), !reserved) << b;
    if (m) {
      ++valid;
      EXPECT_EQ(m->to_byte(), b);
    }
  }
  EXPECT_EQ(valid, 3 * 3 * 2 * 2 * 2);
}

TEST(DjiMessages, FullBroadcastIs124Bytes) {
  EXPECT_EQ(flight_data_size(kAllBroadcastItems), 124U);
  FlightData fd;
  fd.flag = kAllBroadcastItems;
  EXPECT_EQ(encode_payload(fd).size, 124U);
  fd.flag = item_bit(BroadcastItem::flight_status);
  EXPECT_EQ(encode_payload(fd).size, 3U);
}

TEST(DjiMessages, FlightDataRefusesUnknownBitsAndWrongLengths) {
  FlightData fd;
  fd.flag = item_bit(BroadcastItem::battery) | item_bit(BroadcastItem::quaternion);
  auto p = encode_payload(fd);
  EXPECT_TRUE(FlightData::decode(p.view()));
  EXPECT_FALSE(FlightData::decode(p.view().first(p.size - 1)));
  p.bytes[1] |= 0x10;  // bit 12
  EXPECT_FALSE(FlightData::decode(p.view()));
}

TEST(DjiMessages, VersionNameAsTheSdkReadsIt) {
  const auto v = parse_version_name("SDK-v1.0 BETA M100-03.01.01.00");
  ASSERT_TRUE(v);
  EXPECT_EQ(v->hardware, "M100");
  EXPECT_EQ(v->firmware, 0x03010A00U);
  const auto a3 = parse_version_name("SDK-v1.0 BETA A3-03.02.15.62");
  ASSERT_TRUE(a3);
  EXPECT_EQ(a3->hardware, "A3");
  EXPECT_EQ(a3->firmware, firmware_version(3, 2, 15, 62));
  EXPECT_FALSE(parse_version_name("garbage"));
  EXPECT_FALSE(parse_version_name("SDK M100-3.1"));
}

TEST(DjiMessages, VersionReplyLayout) {
  VersionReply r{kVersionNotActivated, 0x11223344, "0123456789", "SDK-v1.0 BETA M100-03.01.01.00"};
  const auto p = encode_payload(r);
  ASSERT_EQ(p.size, 49U);
  EXPECT_EQ(p.bytes[0], 0x01);
  EXPECT_EQ(p.bytes[1], 0xFF);
  EXPECT_EQ(p.bytes[2], 0x44);
  EXPECT_EQ(p.bytes[6], '0');
  EXPECT_EQ(p.bytes[16], 0) << "NUL after 10 serial characters";
  EXPECT_EQ(p.bytes[17], 'S');
  EXPECT_EQ(VersionReply::decode(p.view()), r);
}

TEST(DjiMessages, VirtualRcIsToldApartByLength) {
  const auto s = encode_payload(VirtualRcSettings{true, false});
  EXPECT_TRUE(std::holds_alternative<VirtualRcSettings>(*decode_message(0x05, 0x00, s.view())));
  VirtualRcData d;
  d.channels.fill(1024);
  const auto dp = encode_payload(d);
  EXPECT_TRUE(std::holds_alternative<VirtualRcData>(*decode_message(0x05, 0x00, dp.view())));
  EXPECT_FALSE(decode_message(0x05, 0x00, dp.view().first(10)));
}

TEST(DjiMessages, MalformedPayloadsAreRefused) {
  const std::vector<std::uint8_t> two{1, 1};
  const std::vector<std::uint8_t> bad{7};
  EXPECT_FALSE(decode_message(0x01, 0x00, two));  // control authority is one byte
  EXPECT_FALSE(decode_message(0x01, 0x00, bad));  // 7 is neither obtain nor release
  EXPECT_FALSE(decode_message(0x01, 0x05, bad));
  EXPECT_FALSE(decode_message(0x01, 0x01, std::vector<std::uint8_t>{1, 5}));  // task 5 unknown
  EXPECT_FALSE(decode_message(0x00, 0x01, two));
  EXPECT_FALSE(decode_message(0x09, 0x09, two));
  EXPECT_FALSE(decode_message(0x00, 0xFE, std::vector<std::uint8_t>(101)));
  EXPECT_FALSE(AckCode::decode(bad));
}

// ---- random round trip ---------------------------------------------------------

struct Random {
  std::mt19937_64 rng;
  float f() { return std::uniform_real_distribution<float>(-1e4F, 1e4F)(rng); }
  double d() { return std::uniform_real_distribution<double>(-3.2, 3.2)(rng); }
  template <typename T>
  T i() {
    return static_cast<T>(rng());
  }
};

template <typename M>
void round_trip(const M& m, std::mt19937_64& rng) {
  const FrameHeader h{static_cast<std::uint8_t>(rng() % 32), false, Encryption::none,
                      static_cast<std::uint16_t>(rng())};
  const auto frame = make_message(h, m);
  ASSERT_GT(frame.size, 0U);
  FrameParser p;
  std::optional<Message> got;
  FrameHeader got_h;
  p.feed(frame.view(), [&](const FrameView& v) {
    got = decode_message(v);
    got_h = v.header;
  });
  ASSERT_TRUE(got) << typeid(M).name();
  EXPECT_EQ(got_h, h);
  ASSERT_TRUE(std::holds_alternative<M>(*got)) << typeid(M).name();
  if constexpr (std::is_same_v<M, FlightData>) {
    EXPECT_TRUE(std::get<M>(*got).same_items(m));
  } else {
    EXPECT_EQ(std::get<M>(*got), m) << typeid(M).name();
  }
}

TEST(DjiMessages, RandomRoundTripOfEveryType) {
  const char* seed_env = std::getenv("DJI_MESSAGES_SEED");
  Random r{std::mt19937_64(seed_env ? std::strtoull(seed_env, nullptr, 10) : 42)};
  for (int n = 0; n < 2000; ++n) {
    round_trip(VersionQuery{}, r.rng);
    ActivateRequest a{r.i<std::uint32_t>(), r.i<std::uint32_t>(), r.i<std::uint32_t>(), {}};
    for (auto& b : a.bundle_id) b = r.i<std::uint8_t>();
    round_trip(a, r.rng);
    BroadcastFrequency bf;
    for (auto& c : bf.codes) c = static_cast<std::uint8_t>(r.rng() % 6);
    round_trip(bf, r.rng);
    DataToMobile dm;
    dm.size = r.rng() % 101;
    for (std::size_t i = 0; i < dm.size; ++i) dm.bytes[i] = r.i<std::uint8_t>();
    round_trip(dm, r.rng);
    round_trip(ControlAuthorityRequest{r.rng() % 2 == 0}, r.rng);
    const TaskCommand tasks[] = {TaskCommand::go_home, TaskCommand::take_off, TaskCommand::land};
    round_trip(TaskRequest{r.i<std::uint8_t>(), tasks[r.rng() % 3]}, r.rng);
    MovementMode mode{static_cast<HorizontalMode>(r.rng() % 3),
                      static_cast<VerticalMode>(r.rng() % 3), static_cast<YawMode>(r.rng() % 2),
                      static_cast<HorizontalFrame>(r.rng() % 2), r.rng() % 2 == 0};
    round_trip(MovementControl{mode, r.f(), r.f(), r.f(), r.f()}, r.rng);
    round_trip(ArmRequest{r.rng() % 2 == 0}, r.rng);
    round_trip(VirtualRcSettings{r.rng() % 2 == 0, r.rng() % 2 == 0}, r.rng);
    VirtualRcData vd;
    for (auto& c : vd.channels) c = r.i<std::uint32_t>();
    round_trip(vd, r.rng);
    round_trip(LostAuthority{r.i<std::uint8_t>()}, r.rng);

    FlightData fd;
    fd.flag = static_cast<std::uint16_t>(r.rng() & kAllBroadcastItems);
    fd.time = {r.i<std::uint32_t>(), r.i<std::uint32_t>(), r.i<std::uint8_t>()};
    fd.q_ground_body = {r.f(), r.f(), r.f(), r.f()};
    fd.acceleration = {r.f(), r.f(), r.f()};
    fd.velocity = {
        {r.f(), r.f(), r.f()}, r.rng() % 2 == 0, static_cast<std::uint8_t>(r.rng() % 16)};
    fd.angular_rate_rad_s = {r.f(), r.f(), r.f()};
    fd.position = {r.d(), r.d(), r.f(), r.f(), static_cast<std::uint8_t>(r.rng() % 6)};
    fd.magnetometer = {r.i<std::int16_t>(), r.i<std::int16_t>(), r.i<std::int16_t>()};
    fd.rc = {r.i<std::int16_t>(), r.i<std::int16_t>(), r.i<std::int16_t>(),
             r.i<std::int16_t>(), r.i<std::int16_t>(), r.i<std::int16_t>()};
    fd.gimbal = {r.f(), r.f(), r.f(), r.i<std::uint8_t>()};
    fd.flight_status = static_cast<std::uint8_t>(1 + r.rng() % 5);
    fd.battery_pct = static_cast<std::uint8_t>(r.rng() % 101);
    fd.control_device = {r.i<std::uint8_t>(), static_cast<std::uint8_t>(r.rng() % 8),
                         r.rng() % 2 == 0, r.rng() % 2 == 0};
    round_trip(fd, r.rng);
    if (HasFatalFailure()) return;
  }
}

TEST(DjiMessages, RandomRoundTripOfReplies) {
  std::mt19937_64 rng(99);
  for (int n = 0; n < 500; ++n) {
    std::string serial, name;
    for (int i = 0; i < 10; ++i) serial.push_back(static_cast<char>('A' + rng() % 26));
    for (std::size_t i = 0, k = rng() % 32; i < k; ++i)
      name.push_back(static_cast<char>(' ' + rng() % 90));
    const VersionReply v{static_cast<std::uint16_t>(rng()), static_cast<std::uint32_t>(rng()),
                         serial, name};
    EXPECT_EQ(VersionReply::decode(encode_payload(v).view()), v);
    const AckCode a{static_cast<std::uint16_t>(rng())};
    EXPECT_EQ(AckCode::decode(encode_payload(a).view()), a);
  }
}

}  // namespace
}  // namespace firmware_bridge::dji
