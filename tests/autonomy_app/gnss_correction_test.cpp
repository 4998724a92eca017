// The autonomy's use of the base station's correction: adopted only at control
// steps, rotated from NED into the field frame and subtracted from the
// horizontal position, dropped after the stale timeout, refused for another
// field or when malformed, and ordered by sample time.
#include "autonomy/app/gnss_correction.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <optional>
#include <vector>

namespace autonomy::app {
namespace {

namespace telemetry = firmware_bridge::telemetry;
using firmware_bridge::field_frame::FieldFrame;

const std::filesystem::path kOnboard =
    std::filesystem::path(HILRIG_TEST_SOURCE_DIR) / "models/autonomy/onboard.yaml";

FieldFrame enu_field() {
  return FieldFrame({24.4539, 54.3773, 5.0}, std::numbers::pi / 2);  // x east, y north
}

std::string datagram(double t_utc_s, std::array<double, 3> offset_ned_m,
                     telemetry::CorrectionStatus status = telemetry::CorrectionStatus::correcting,
                     double field_latitude_deg = 24.4539) {
  telemetry::GnssCorrectionMessage m;
  m.station = "base";
  m.t_utc_s = t_utc_s;
  m.status = status;
  m.field = {field_latitude_deg, 54.3773, 5.0, 90.0};
  m.surveyed = {24.4534, 54.3768, 6.5};
  if (status == telemetry::CorrectionStatus::correcting) m.offset_ned_m = offset_ned_m;
  m.fixes = 10;
  m.window_s = 2;
  return telemetry::encode(m);
}

std::span<const std::uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const std::uint8_t*>(s.data()), s.size()};
}

TEST(GnssCorrection, ParametersComeFromTheOnboardFile) {
  const auto p = GnssCorrectionParams::load(kOnboard);
  EXPECT_DOUBLE_EQ(p.stale_timeout_s, 3.0);
}

TEST(GnssCorrection, AppliesTheOffsetInTheFieldFrameFromTheNextStep) {
  const FieldFrame field = enu_field();
  GnssCorrection c(GnssCorrectionParams::load(kOnboard), field);
  planning::MavState mav;
  mav.p_world_m = {10.0, 20.0, 8.0};
  c.on_datagram(bytes(datagram(100.0, {2.0, -1.0, 5.0})));  // 2 m north, 1 m west, 5 m down
  EXPECT_FALSE(c.active());                                 // held until the step
  c.apply(mav);
  EXPECT_DOUBLE_EQ(mav.p_world_m[0], 10.0);
  EXPECT_EQ(c.step(1.0), GnssCorrection::Change::started);
  EXPECT_NEAR(c.offset_field_m().x(), -1.0, 1e-12);  // east
  EXPECT_NEAR(c.offset_field_m().y(), 2.0, 1e-12);   // north
  c.apply(mav);
  EXPECT_NEAR(mav.p_world_m[0], 11.0, 1e-12);
  EXPECT_NEAR(mav.p_world_m[1], 18.0, 1e-12);
  EXPECT_DOUBLE_EQ(mav.p_world_m[2], 8.0);  // the height is the barometer's
}

TEST(GnssCorrection, GoesStaleAfterTheTimeoutAndComesBack) {
  const FieldFrame field = enu_field();
  GnssCorrectionParams p;
  p.stale_timeout_s = 3.0;
  GnssCorrection c(p, field);
  c.on_datagram(bytes(datagram(100.0, {1, 1, 0})));
  EXPECT_EQ(c.step(10.0), GnssCorrection::Change::started);
  EXPECT_EQ(c.step(12.0), GnssCorrection::Change::none);
  EXPECT_EQ(c.step(13.0), GnssCorrection::Change::none);  // exactly the timeout: still fresh
  EXPECT_EQ(c.step(13.02), GnssCorrection::Change::stopped);
  EXPECT_FALSE(c.active());
  EXPECT_EQ(c.offset_field_m(), Eigen::Vector2d::Zero());
  // Surveying and no-fix messages do not revive it; a correcting one does.
  c.on_datagram(bytes(datagram(104.0, {}, telemetry::CorrectionStatus::no_fix)));
  EXPECT_EQ(c.step(14.0), GnssCorrection::Change::none);
  c.on_datagram(bytes(datagram(105.0, {3, 0, 0})));
  EXPECT_EQ(c.step(15.0), GnssCorrection::Change::started);
  EXPECT_EQ(c.counters().starts, 2u);
  EXPECT_EQ(c.counters().stops, 1u);
  EXPECT_EQ(c.counters().not_correcting, 1u);
}

TEST(GnssCorrection, RefusesGarbageAnotherFieldAndOldMessages) {
  const FieldFrame field = enu_field();
  auto params = GnssCorrectionParams::load(kOnboard);
  params.blend_s = 0;  // each adopted offset at once: what was adopted shows at the step
  GnssCorrection c(params, field);
  c.on_datagram(bytes("{\"type\":\"downlink\"}"));
  EXPECT_EQ(c.counters().malformed, 1u);
  EXPECT_EQ(c.last_error(), "type: expected \"gnss_correction\"");
  c.on_datagram(bytes(datagram(100.0, {1, 0, 0}, telemetry::CorrectionStatus::correcting,
                               24.4549)));  // 111 m further north
  EXPECT_EQ(c.counters().wrong_field, 1u);
  EXPECT_EQ(c.step(1.0), GnssCorrection::Change::none);
  c.on_datagram(bytes(datagram(101.0, {1, 0, 0})));
  c.on_datagram(bytes(datagram(100.5, {9, 0, 0})));  // older than the one held
  c.step(1.25);
  EXPECT_NEAR(c.offset_field_m().y(), 1.0, 1e-12);
  c.on_datagram(bytes(datagram(101.0, {9, 0, 0})));  // the same sample again
  c.step(1.5);
  EXPECT_NEAR(c.offset_field_m().y(), 1.0, 1e-12);
  EXPECT_EQ(c.counters().out_of_order, 2u);
  // Two arriving between adoptions: the newest wins.
  c.on_datagram(bytes(datagram(102.0, {2, 0, 0})));
  c.on_datagram(bytes(datagram(103.0, {3, 0, 0})));
  c.step(1.75);
  EXPECT_NEAR(c.offset_field_m().y(), 3.0, 1e-12);
}

// A new offset comes in over blend_s, from the one in effect, for the position now and for
// a camera frame's past time alike; the first one after none applies at once.
TEST(GnssCorrection, ANewOffsetIsBlendedInFromTheOneInEffect) {
  const FieldFrame field = enu_field();
  const auto params = GnssCorrectionParams::load(kOnboard);
  ASSERT_DOUBLE_EQ(params.blend_s, 1.0);
  GnssCorrection c(params, field);
  c.on_datagram(bytes(datagram(100.0, {1.0, 0, 0})));  // 1 m north
  c.step(10.0);
  EXPECT_NEAR(c.offset_field_m().y(), 1.0, 1e-12) << "the first at once";
  c.on_datagram(bytes(datagram(101.0, {1.4, 0, 0})));
  c.step(11.0);
  EXPECT_NEAR(c.offset_field_m().y(), 1.0, 1e-12) << "the blend starts from the one in effect";
  c.step(11.25);
  EXPECT_NEAR(c.offset_field_m().y(), 1.1, 1e-12);
  planning::MavState mav;
  mav.p_world_m = {0, 10, 4};
  c.apply(mav);
  EXPECT_NEAR(mav.p_world_m[1], 8.9, 1e-12);
  c.step(11.5);
  EXPECT_NEAR(c.offset_field_m().y(), 1.2, 1e-12);
  // A newer one half way through: from where the blend had got to.
  c.on_datagram(bytes(datagram(102.0, {0.2, 0, 0})));
  c.step(11.75);
  EXPECT_NEAR(c.offset_field_m().y(), 1.3, 1e-12);
  c.step(12.75);
  EXPECT_NEAR(c.offset_field_m().y(), 0.2, 1e-12);
  // The past: a frame at 11.25 s had 1.1 m, one at 12.25 s half way from 1.3 to 0.2.
  EXPECT_NEAR(c.offset_field_at(11.25).y(), 1.1, 1e-12);
  EXPECT_NEAR(c.offset_field_at(12.25).y(), 0.75, 1e-12);
}

// Lockstep determinism: a datagram read a few steps later (UDP trailing the pty
// under load) is adopted at the same step, and a past position gets the offset
// in effect at its own time.
TEST(GnssCorrection, ADatagramReadLaterWithinTheCellIsAdoptedAtTheSameStep) {
  const FieldFrame field = enu_field();
  const auto params = GnssCorrectionParams::load(kOnboard);
  ASSERT_DOUBLE_EQ(params.adopt_grid_s, 0.25);
  std::vector<double> adopted_at;
  for (const int late_steps : {0, 3, 7}) {
    GnssCorrection c(params, field);
    std::optional<double> first_active;
    for (int k = 0; k < 40; ++k) {
      const double t = 0.99 + 0.02 * k;
      if (k == 2 + late_steps) c.on_datagram(bytes(datagram(100.0, {2.0, 0, 0})));
      c.step(t);
      if (c.active() && !first_active) first_active = t;
    }
    ASSERT_TRUE(first_active) << "late by " << late_steps << " steps";
    adopted_at.push_back(*first_active);
    EXPECT_NEAR(*first_active, 1.25, 0.011) << "the first step of the next quarter second";
    EXPECT_EQ(c.offset_field_at(1.2), Eigen::Vector2d::Zero()) << "not yet in effect then";
    EXPECT_NEAR(c.offset_field_at(1.3).y(), 2.0, 1e-12);
    EXPECT_EQ(c.offset_field_at(1.3 + params.stale_timeout_s + 0.5), Eigen::Vector2d::Zero())
        << "stale by then";
  }
  EXPECT_EQ(adopted_at[0], adopted_at[1]);
  EXPECT_EQ(adopted_at[0], adopted_at[2]);
}

}  // namespace
}  // namespace autonomy::app
