// The base station's correction message: exact round trips, every malformed
// field named, a correcting message without an offset refused, and random
// bytes or mutated datagrams never decoding into garbage or crashing.
#include "firmware_bridge/telemetry/gnss_correction.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

namespace firmware_bridge::telemetry {
namespace {

std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

GnssCorrectionMessage random_message(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  GnssCorrectionMessage m;
  m.station = "base" + std::to_string(rng() % 3);
  m.seq = rng() % 100000;
  m.t_utc_s = 1'489'838'400.0 + std::floor(std::abs(u(rng)) * 5000.0) * 0.2;
  m.status = static_cast<CorrectionStatus>(rng() % 3);
  m.field = {24.0 + u(rng), 54.0 + u(rng), 5.0 + u(rng), 90.0 + 10 * u(rng)};
  m.surveyed = {24.0 + u(rng), 54.0 + u(rng), 6.0 + u(rng)};
  if (m.status == CorrectionStatus::correcting || rng() % 2)
    m.offset_ned_m = std::array<double, 3>{8 * u(rng), 8 * u(rng), 12 * u(rng)};
  m.fixes = static_cast<std::uint32_t>(rng() % 50);
  m.window_s = 2.0;
  return m;
}

TEST(GnssCorrection, RoundTripsRandomMessagesExactly) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    const auto m = random_message(rng);
    std::string error;
    const auto back = decode_gnss_correction(bytes(encode(m)), &error);
    ASSERT_TRUE(back) << error;
    EXPECT_EQ(*back, m) << encode(m);
  }
}

TEST(GnssCorrection, OffsetIsWrittenOnlyWhenPresent) {
  GnssCorrectionMessage m;
  m.station = "base";
  m.status = CorrectionStatus::surveying;
  EXPECT_EQ(encode(m).find("offset_ned_m"), std::string::npos);
  m.status = CorrectionStatus::correcting;
  m.offset_ned_m = std::array<double, 3>{1.5, -2.25, 0.5};
  EXPECT_NE(encode(m).find("\"offset_ned_m\":[1.5,-2.25,0.5]"), std::string::npos) << encode(m);
}

TEST(GnssCorrection, MalformedDatagramsNameTheField) {
  std::mt19937_64 rng(1);
  GnssCorrectionMessage m = random_message(rng);
  m.status = CorrectionStatus::correcting;
  m.offset_ned_m = std::array<double, 3>{1, 2, 3};
  const std::string good = encode(m);
  std::string error;
  auto expect_error = [&](std::string text, const std::string& want) {
    EXPECT_FALSE(decode_gnss_correction(bytes(text), &error)) << text;
    EXPECT_EQ(error, want) << text;
  };
  expect_error("{not json", "datagram: not valid JSON");
  expect_error("[1]", "datagram: expected a JSON object");
  expect_error(R"({"type":"downlink"})", "type: expected \"gnss_correction\"");
  expect_error(R"({"type":"gnss_correction","version":2})", "version: expected 1");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  expect_error(replaced("\"offset_ned_m\"", "\"offset_nedm\""),
               "offset_ned_m: missing (status correcting)");
  expect_error(replaced("\"status\":\"correcting\"", "\"status\":\"fine\""),
               "status: expected surveying, correcting or no_fix");
  expect_error(replaced("\"seq\":", "\"seq\":-"), "seq: expected a non-negative integer");
  auto edited = nlohmann::json::parse(good);
  edited["field"]["latitude_deg"] = 95;
  expect_error(edited.dump(), "field.latitude_deg: expected -90..90");
  expect_error(replaced("\"surveyed\"", "\"survey\""), "surveyed: missing");
  expect_error(replaced("\"offset_ned_m\":[", "\"offset_ned_m\":[0,"),
               "offset_ned_m: expected 3 numbers");
  expect_error(replaced("\"station\":\"", "\"station\":1,\"x\":\""), "station: expected a string");
}

TEST(GnssCorrection, RandomBytesAndMutationsNeverCrash) {
  std::mt19937_64 rng(11);
  std::vector<std::uint8_t> junk(300);
  for (int i = 0; i < 3000; ++i) {
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    EXPECT_FALSE(decode_gnss_correction(std::span(junk.data(), rng() % junk.size())));
  }
  // Mutated good datagrams either fail with a message or decode to a message
  // that passes the same checks (a digit changed inside a number).
  const std::string good = encode(random_message(rng));
  for (int i = 0; i < 3000; ++i) {
    std::string s = good;
    s[rng() % s.size()] = static_cast<char>(rng());
    std::string error;
    const auto m = decode_gnss_correction(bytes(s), &error);
    if (!m) {
      EXPECT_FALSE(error.empty());
    }
  }
}

}  // namespace
}  // namespace firmware_bridge::telemetry
