// The control step's inputs: the GNSS correction applied with its log lines,
// the foot switches as flags, and the mission inputs from the state.
#include "autonomy/app/step_inputs.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace autonomy::app {
namespace {

namespace telemetry = firmware_bridge::telemetry;

std::string correction_datagram(double t_utc_s) {
  telemetry::GnssCorrectionMessage m;
  m.station = "base";
  m.t_utc_s = t_utc_s;
  m.status = telemetry::CorrectionStatus::correcting;
  m.field = {24.4539, 54.3773, 5.0, 90.0};
  m.surveyed = {24.4534, 54.3768, 6.5};
  m.offset_ned_m = {2.0, -1.0, 0.0};  // 2 m north, 1 m west
  m.fixes = 10;
  m.window_s = 2;
  return telemetry::encode(m);
}

TEST(StepInputs, CorrectionStartsAppliesAndStopsWithALineEach) {
  const firmware_bridge::field_frame::FieldFrame field({24.4539, 54.3773, 5.0},
                                                       std::numbers::pi / 2);  // x east
  GnssCorrectionParams p;
  p.stale_timeout_s = 3.0;
  GnssCorrection c(p, field);
  planning::MavState mav;
  mav.p_world_m = {10, 20, 8};
  EXPECT_FALSE(correct_position(c, 1.0, mav));  // nothing received: no line, no offset
  EXPECT_DOUBLE_EQ(mav.p_world_m[0], 10.0);
  const auto d = correction_datagram(100.0);
  c.on_datagram({reinterpret_cast<const std::uint8_t*>(d.data()), d.size()});
  const auto started = correct_position(c, 2.0, mav);
  ASSERT_TRUE(started);
  EXPECT_EQ(*started, "GNSS corrections from the base station start: offset (-1.00, 2.00) m");
  EXPECT_NEAR(mav.p_world_m[0], 11.0, 1e-9);
  EXPECT_NEAR(mav.p_world_m[1], 18.0, 1e-9);
  EXPECT_DOUBLE_EQ(mav.p_world_m[2], 8.0);
  planning::MavState later;
  later.p_world_m = {10, 20, 8};
  EXPECT_FALSE(correct_position(c, 3.0, later));  // still in effect, no new line
  EXPECT_NEAR(later.p_world_m[0], 11.0, 1e-9);
  planning::MavState stale;
  stale.p_world_m = {10, 20, 8};
  const auto stopped = correct_position(c, 6.0, stale);
  ASSERT_TRUE(stopped);
  EXPECT_EQ(*stopped, "GNSS corrections stop: none for 3.0 s; using the raw GNSS position");
  EXPECT_DOUBLE_EQ(stale.p_world_m[0], 10.0);
}

TEST(StepInputs, SwitchBitsAsFlags) {
  const auto closed = switches_closed(0b1000'0101);
  EXPECT_EQ(closed, (std::array<bool, 8>{true, false, true, false, false, false, false, true}));
  EXPECT_EQ(switches_closed(0), (std::array<bool, 8>{}));
}

TEST(StepInputs, MissionInputsFromTheState) {
  FcState s;
  s.t_s = 12.5;
  s.mav.p_world_m = {1, 2, 3};
  s.mav.yaw_rad = 0.5;
  s.status = missions::FcStatus::in_air;
  missions::TargetEstimate target;
  target.p_world_m = {4, 5};
  target.visible = true;
  const auto in = mission_inputs(s, true, target, std::uint8_t{0b11});
  EXPECT_DOUBLE_EQ(in.t_s, 12.5);
  EXPECT_EQ(in.mav.p_world_m, s.mav.p_world_m);
  EXPECT_DOUBLE_EQ(in.mav.yaw_rad, 0.5);
  EXPECT_EQ(in.fc_status, missions::FcStatus::in_air);
  EXPECT_TRUE(in.has_authority);
  ASSERT_TRUE(in.target);
  EXPECT_EQ(in.target->p_world_m, target.p_world_m);
  ASSERT_TRUE(in.foot_switches);
  EXPECT_TRUE((*in.foot_switches)[0] && (*in.foot_switches)[1] && !(*in.foot_switches)[2]);
  const auto bare = mission_inputs(s, false, std::nullopt, std::nullopt);
  EXPECT_FALSE(bare.has_authority);
  EXPECT_FALSE(bare.target);
  EXPECT_FALSE(bare.foot_switches);
}

}  // namespace
}  // namespace autonomy::app
