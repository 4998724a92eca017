// The descent's visual servo against kinematics: a MAV and a disk with known
// motions, images of the disk's offset at 10 Hz with a latency, the flight
// controller's velocity estimate off by a known error.
#include "autonomy/missions/relative_servo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>

namespace autonomy::missions {
namespace {

struct Motion {
  std::array<double, 2> v_mav_true_m_s{};
  std::array<double, 2> v_mav_error_m_s{};  // estimate minus truth
  std::array<double, 2> v_disk_m_s{};
  std::array<double, 2> offset0_m{1.0, -0.5};  // disk minus MAV at t = 0
  double latency_s = 0.1;
};

// Runs `seconds` at 50 Hz with an image every `image_period_s`; returns the true offset
// at the end.
std::array<double, 2> run(RelativeServo& servo, const Motion& m, double seconds,
                          double image_period_s = 0.1) {
  const int ticks_per_image = static_cast<int>(std::lround(image_period_s / 0.02));
  const double dt = 0.02;
  std::deque<std::pair<double, std::array<double, 2>>> exposed;  // (t, true offset)
  std::array<double, 2> offset = m.offset0_m;
  servo.reset(0.0);
  int tick = 0;
  for (double t = 0; t < seconds - 1e-9; t += dt, ++tick) {
    servo.predict(
        t, {m.v_mav_true_m_s[0] + m.v_mav_error_m_s[0], m.v_mav_true_m_s[1] + m.v_mav_error_m_s[1]},
        m.v_disk_m_s);
    exposed.emplace_back(t, offset);
    while (exposed.size() > 1 && exposed[1].first <= t - m.latency_s + 1e-9) exposed.pop_front();
    if (tick % ticks_per_image == 0 && exposed.front().first <= t - m.latency_s + 1e-9)
      servo.correct(exposed.front().first, exposed.front().second);
    for (int i = 0; i < 2; ++i) offset[i] += (m.v_disk_m_s[i] - m.v_mav_true_m_s[i]) * dt;
  }
  return offset;
}

RelativeServoParams params() {
  return {0.5, 2.0, 0.4, 0.5};
}

TEST(RelativeServo, CarriesTheOffsetOverTheImagesLatency) {
  RelativeServo servo(params());
  Motion m;
  m.v_mav_true_m_s = {0.5, 0.2};  // the MAV moves, the images are 0.1 s old
  const auto truth = run(servo, m, 3.0);
  EXPECT_TRUE(servo.fresh(3.0));
  // Within a control step's motion (0.5 m/s for 20 ms).
  EXPECT_NEAR(servo.offset_m()[0], truth[0], 0.012);
  EXPECT_NEAR(servo.offset_m()[1], truth[1], 0.012);
  EXPECT_NEAR(servo.velocity_error_m_s()[0], 0.0, 0.01);
  EXPECT_NEAR(servo.relative_velocity_m_s()[0], -0.5, 0.01);
}

TEST(RelativeServo, EstimatesTheFlightControllersVelocityError) {
  RelativeServo servo(params());
  Motion m;
  m.v_mav_error_m_s = {0.2, -0.1};  // the MAV stands still, its estimate says it moves
  m.v_disk_m_s = {0.3, 0.0};        // a disk on a moving base
  const auto truth = run(servo, m, 5.0);
  EXPECT_NEAR(servo.velocity_error_m_s()[0], 0.2, 0.01);
  EXPECT_NEAR(servo.velocity_error_m_s()[1], -0.1, 0.01);
  // The relative velocity is the truth's (0.3, 0), not the estimate's (0.1, 0.1).
  EXPECT_NEAR(servo.relative_velocity_m_s()[0], 0.3, 0.01);
  EXPECT_NEAR(servo.relative_velocity_m_s()[1], 0.0, 0.01);
  EXPECT_NEAR(servo.offset_m()[0], truth[0], 0.01);
  EXPECT_NEAR(servo.offset_m()[1], truth[1], 0.01);
}

// The box search takes its images only while level and slow, seconds apart: the same
// error is found, without overshooting to the clip.
TEST(RelativeServo, SparseImagesGiveTheSameErrorWithoutOvershoot) {
  RelativeServoParams p = params();
  p.max_image_age_s = 5.0;
  RelativeServo servo(p);
  Motion m;
  m.v_mav_error_m_s = {0.2, -0.1};
  // Runs of 3, 6, ... 30 s from the start (run() resets): the estimate along the way.
  double most = 0;
  std::array<double, 2> truth{};
  for (int i = 1; i <= 10; ++i) {
    truth = run(servo, m, 3.0 * i, 2.5);
    most = std::max(most, std::fabs(servo.velocity_error_m_s()[0]));
  }
  EXPECT_NEAR(servo.velocity_error_m_s()[0], 0.2, 0.02);
  EXPECT_NEAR(servo.velocity_error_m_s()[1], -0.1, 0.02);
  EXPECT_LT(most, 0.25);
  EXPECT_NEAR(servo.offset_m()[0], truth[0], 0.05);
}

TEST(RelativeServo, ClipsTheErrorAndForgetsItOnReset) {
  RelativeServo servo(params());
  Motion m;
  m.v_mav_error_m_s = {2.0, 0.0};  // beyond any flight controller: clipped
  run(servo, m, 5.0);
  EXPECT_DOUBLE_EQ(servo.velocity_error_m_s()[0], params().max_bias_m_s);
  servo.reset(5.0);
  EXPECT_FALSE(servo.fresh(5.0));
  EXPECT_DOUBLE_EQ(servo.velocity_error_m_s()[0], 0.0);
}

TEST(RelativeServo, IsNotFreshWithoutRecentImages) {
  RelativeServo servo(params());
  EXPECT_FALSE(servo.fresh(0.0));
  servo.reset(0.0);
  servo.predict(0.0, {0, 0}, {0, 0});
  servo.correct(0.0, {0.2, 0.1});
  EXPECT_TRUE(servo.fresh(0.0 + params().max_image_age_s));
  EXPECT_FALSE(servo.fresh(0.01 + params().max_image_age_s));
  EXPECT_DOUBLE_EQ(servo.offset_m()[0], 0.2);
}

}  // namespace
}  // namespace autonomy::missions
