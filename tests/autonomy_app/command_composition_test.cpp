// The period's attitude command from the mission's outputs and the MPC.
#include "autonomy/app/command_composition.hpp"

#include <gtest/gtest.h>

namespace autonomy::app {
namespace {

using missions::FcStatus;

struct FakeMpc {
  int calls = 0;
  planning::NavigationTarget target{};
  planning::OperationMode mode{};
  MpcStep step() {
    return [this](const planning::NavigationTarget& t, planning::OperationMode m) {
      ++calls;
      target = t;
      mode = m;
      planning::AttitudeCommand c;
      c.roll_rad = 0.1;
      c.pitch_rad = -0.2;
      c.climb_rate_m_s = 0.5;
      c.yaw_rate_rad_s = 0.3;
      return c;
    };
  }
};

TEST(CommandComposition, NavigationInTheAirFliesTheMpc) {
  FakeMpc mpc;
  missions::MissionOutputs out;
  out.navigation = planning::NavigationTarget{{1, 2, 3}, {0, 0, 0}, 0.7};
  out.mode = planning::OperationMode::kExploration;
  const auto c = compose_command(out, FcStatus::in_air, mpc.step());
  EXPECT_EQ(mpc.calls, 1);
  EXPECT_EQ(mpc.target.p_world_m, out.navigation->p_world_m);
  EXPECT_EQ(mpc.mode, planning::OperationMode::kExploration);
  EXPECT_DOUBLE_EQ(c.roll_rad, 0.1);
  EXPECT_DOUBLE_EQ(c.pitch_rad, -0.2);
  EXPECT_DOUBLE_EQ(c.climb_rate_m_s, 0.5);
  EXPECT_DOUBLE_EQ(c.yaw_rate_rad_s, 0.3);
}

TEST(CommandComposition, TheMissionsYawRateReplacesTheMpcsInTheAir) {
  FakeMpc mpc;
  missions::MissionOutputs out;
  out.navigation = planning::NavigationTarget{};
  out.yaw_rate_rad_s = -0.4;
  out.climb_rate_m_s = 2.0;  // ignored while navigating
  const auto c = compose_command(out, FcStatus::in_air, mpc.step());
  EXPECT_DOUBLE_EQ(c.yaw_rate_rad_s, -0.4);
  EXPECT_DOUBLE_EQ(c.climb_rate_m_s, 0.5);
  EXPECT_DOUBLE_EQ(c.roll_rad, 0.1);
}

TEST(CommandComposition, OnTheGroundOrInATaskItIsAHoverRequest) {
  FakeMpc mpc;
  missions::MissionOutputs out;
  out.navigation = planning::NavigationTarget{};
  out.yaw_rate_rad_s = 0.4;
  for (const auto status : {FcStatus::standby, FcStatus::taking_off, FcStatus::landing}) {
    const auto c = compose_command(out, status, mpc.step());
    EXPECT_DOUBLE_EQ(c.roll_rad, 0.0);
    EXPECT_DOUBLE_EQ(c.pitch_rad, 0.0);
    EXPECT_DOUBLE_EQ(c.climb_rate_m_s, 0.0);
    EXPECT_DOUBLE_EQ(c.yaw_rate_rad_s, 0.0);
  }
  EXPECT_EQ(mpc.calls, 0);
}

TEST(CommandComposition, WithoutNavigationTheMissionsClimbRate) {
  FakeMpc mpc;
  missions::MissionOutputs out;
  out.climb_rate_m_s = -0.3;  // after touchdown: press down, on any status
  const auto c = compose_command(out, FcStatus::finishing_landing, mpc.step());
  EXPECT_EQ(mpc.calls, 0);
  EXPECT_DOUBLE_EQ(c.climb_rate_m_s, -0.3);
  EXPECT_DOUBLE_EQ(c.roll_rad, 0.0);
  const auto none = compose_command(missions::MissionOutputs{}, FcStatus::in_air, mpc.step());
  EXPECT_DOUBLE_EQ(none.climb_rate_m_s, 0.0);
}

}  // namespace
}  // namespace autonomy::app
