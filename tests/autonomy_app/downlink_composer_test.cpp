// The downlink messages: the step's state, the newest detections and the events
// since the previous message, with sequence numbers; they decode as sent.
#include "autonomy/app/downlink_composer.hpp"

#include <gtest/gtest.h>

namespace autonomy::app {
namespace {

namespace telemetry = firmware_bridge::telemetry;

DownlinkSample sample() {
  DownlinkSample s;
  s.t_fc_s = 42.5;
  s.mission_state = "approach";
  s.mav.p_world_m = {1, 2, 3};
  s.mav.v_world_m_s = {0.5, -0.5, 0};
  s.mav.yaw_rad = 0.25;
  s.command.roll_rad = 0.1;
  s.command.pitch_rad = 0.2;
  s.command.climb_rate_m_s = -0.3;
  s.command.yaw_rate_rad_s = 0.4;
  return s;
}

FusedDetection detection(double stamp_s) {
  return {stamp_s, 1, Eigen::Vector2d(stamp_s, -stamp_s), 0.9, true};
}

TEST(DownlinkComposer, TheStepsStateAndCommand) {
  DownlinkComposer composer("mav2");
  const auto m = composer.compose(sample());
  EXPECT_EQ(m.vehicle, "mav2");
  EXPECT_EQ(m.seq, 0u);
  EXPECT_DOUBLE_EQ(m.t_fc_s, 42.5);
  EXPECT_EQ(m.mission_state, "approach");
  EXPECT_EQ(m.p_world_m, (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(m.v_world_m_s, (std::array<double, 3>{0.5, -0.5, 0}));
  EXPECT_DOUBLE_EQ(m.yaw_rad, 0.25);
  EXPECT_EQ(m.setpoint, (telemetry::DownlinkSetpoint{0.1, 0.2, -0.3, 0.4}));
  EXPECT_FALSE(m.target);
  EXPECT_FALSE(m.height_offset_m);
  EXPECT_TRUE(m.detections.empty());
  EXPECT_TRUE(m.events.empty());
  EXPECT_EQ(composer.compose(sample()).seq, 1u);
}

TEST(DownlinkComposer, TargetAndHeightOffset) {
  DownlinkComposer composer("mav1");
  auto s = sample();
  missions::TargetEstimate t;
  t.p_world_m = {7, 8};
  t.v_world_m_s = {4, 0};
  t.visible = true;
  s.target = t;
  s.height_offset_m = -0.42;
  const auto m = composer.compose(s);
  ASSERT_TRUE(m.target);
  EXPECT_EQ(*m.target, (telemetry::DownlinkTarget{{7, 8}, {4, 0}, true}));
  EXPECT_EQ(m.height_offset_m, -0.42);
  std::string error;
  const auto datagram = telemetry::encode(m);
  const auto back = telemetry::decode_downlink(
      {reinterpret_cast<const std::uint8_t*>(datagram.data()), datagram.size()}, &error);
  ASSERT_TRUE(back) << error;
  EXPECT_EQ(*back, m);
}

TEST(DownlinkComposer, DetectionsAndEventsSinceThePreviousMessage) {
  DownlinkComposer composer("mav1");
  std::vector<FusedDetection> step1, step2;
  for (int i = 0; i < 10; ++i) step1.push_back(detection(i));
  for (int i = 10; i < 20; ++i) step2.push_back(detection(i));
  composer.add_detections(step1);
  composer.add_detections(step2);
  composer.add_event("first_detection");
  composer.add_event("approach");
  const auto m = composer.compose(sample());
  ASSERT_EQ(m.detections.size(), telemetry::kMaxDownlinkDetections);  // the newest 16
  EXPECT_DOUBLE_EQ(m.detections.front().t_fc_s, 4.0);
  EXPECT_DOUBLE_EQ(m.detections.back().t_fc_s, 19.0);
  EXPECT_EQ(m.detections.back(), (telemetry::DownlinkDetection{1, 19.0, {19.0, -19.0}, 0.9, true}));
  EXPECT_EQ(m.events, (std::vector<std::string>{"first_detection", "approach"}));
  const auto next = composer.compose(sample());  // taken: none pending
  EXPECT_TRUE(next.detections.empty());
  EXPECT_TRUE(next.events.empty());
}

}  // namespace
}  // namespace autonomy::app
