// The ground station on encoded downlink datagrams (the codec of
// firmware_bridge/telemetry, as the autonomy sends them).
#include "rig/app/ground_station.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using firmware_bridge::telemetry::DownlinkMessage;
using rig::app::GroundStation;

std::vector<std::uint8_t> datagram(const DownlinkMessage& m) {
  const std::string text = firmware_bridge::telemetry::encode(m);
  return {text.begin(), text.end()};
}

TEST(GroundStation, FollowsEachMavsMissionStateAndItsFirstDetection) {
  GroundStation ground({"mav1", "mav2"});
  DownlinkMessage m{.vehicle = "mav2", .t_fc_s = 3.0, .mission_state = "search"};
  auto r = ground.take(datagram(m));
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->state_changed);
  EXPECT_EQ(r->message, m);
  m.seq = 1;
  m.t_fc_s = 3.2;
  EXPECT_FALSE(ground.take(datagram(m))->state_changed);
  m.seq = 2;
  m.t_fc_s = 4.4;
  m.mission_state = "approach";
  m.events = {"first_detection"};
  EXPECT_TRUE(ground.take(datagram(m))->state_changed);
  m.seq = 3;
  m.t_fc_s = 9.0;  // a second detection event does not move the first
  EXPECT_TRUE(ground.take(datagram(m)));
  const auto& reports = ground.reports();
  EXPECT_EQ(reports[0].state, "-");
  EXPECT_FALSE(reports[0].t_first_detection_s);
  EXPECT_EQ(reports[1].state, "approach");
  EXPECT_EQ(reports[1].t_first_detection_s, 4.4);
  EXPECT_TRUE(std::isnan(reports[1].corrected_height_m));
}

TEST(GroundStation, TheCorrectedHeightIsTheReportedOneOnceTheOffsetIsOn) {
  GroundStation ground({"mav1"});
  DownlinkMessage m{.vehicle = "mav1", .mission_state = "descend", .p_world_m = {1, 2, 3.25}};
  ground.take(datagram(m));
  EXPECT_TRUE(std::isnan(ground.reports()[0].corrected_height_m));
  m.height_offset_m = -0.4;
  ground.take(datagram(m));
  EXPECT_EQ(ground.reports()[0].corrected_height_m, 3.25);
}

TEST(GroundStation, MalformedDatagramsAndStrangersAreCountedNotBelieved) {
  GroundStation ground({"mav1"});
  const std::vector<std::uint8_t> junk = {'{', 'x', 0xff, 0x00};
  EXPECT_FALSE(ground.take(junk));
  auto truncated = datagram({.vehicle = "mav1", .mission_state = "search"});
  truncated.resize(truncated.size() / 2);
  EXPECT_FALSE(ground.take(truncated));
  EXPECT_TRUE(ground.take(datagram({.vehicle = "mav9", .mission_state = "search"})));
  EXPECT_EQ(ground.malformed(), 2u);
  EXPECT_EQ(ground.unknown_vehicle(), 1u);
  EXPECT_EQ(ground.reports()[0].state, "-");
}

}  // namespace
