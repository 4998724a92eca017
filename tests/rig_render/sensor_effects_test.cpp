// The sensor stage against its own definition: mean and spread of the noise,
// vignetting's falloff, exposure and white-balance scaling, limits of the
// random walks, and determinism by seed.
#include "rig/render/sensor_effects.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "test_support.hpp"

namespace rig::render {
namespace {

constexpr double kWhiteLevelDn =
    220.0;  // the documented calibration: radiance 1.0 at nominal exposure

RadianceImage uniform_radiance(const CameraConfig& cam, double relative) {
  RadianceImage r;
  r.width = cam.lens.width_px;
  r.height = cam.lens.height_px;
  r.channels = bytes_per_pixel(cam.format);
  r.data.assign(static_cast<std::size_t>(r.width) * r.height * r.channels,
                static_cast<std::uint16_t>(std::lround(relative * RadianceImage::kRadianceOne)));
  return r;
}

TEST(SensorEffects, NoiseHasTheModelledMeanAndSpread) {
  auto cam = load_camera_config(test::camera_file("landing_front"), 0.25);
  cam.sensor.vignetting_k1 = cam.sensor.vignetting_k2 = 0;
  SensorSimulator sensor(cam, 42);
  Image out;
  FrameTruth truth;
  sensor.expose(uniform_radiance(cam, 0.5), out, truth);
  const double signal = 0.5 * kWhiteLevelDn + cam.sensor.black_level_dn;
  double sum = 0, sum2 = 0;
  for (auto b : out.data) {
    sum += b;
    sum2 += double(b) * b;
  }
  const double n = static_cast<double>(out.data.size());
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double expected_sd = std::sqrt(cam.sensor.read_noise_dn * cam.sensor.read_noise_dn +
                                       cam.sensor.shot_noise_dn_per_dn * signal);
  EXPECT_NEAR(mean, signal, 0.1);
  EXPECT_NEAR(sd, std::hypot(expected_sd, 1 / std::sqrt(12.0)),
              0.05 * expected_sd);  // plus quantisation
  EXPECT_EQ(truth.read_noise_dn, cam.sensor.read_noise_dn);
}

TEST(SensorEffects, VignettingAndExposureScaleTheSignal) {
  auto cam = load_camera_config(test::camera_file("landing_front"), 0.25);
  cam.sensor.read_noise_dn = cam.sensor.shot_noise_dn_per_dn = cam.sensor.black_level_dn = 0;
  SensorSimulator sensor(cam, 1);
  sensor.set_state(cam.sensor.exposure_nominal_s * 0.5, {1, 1, 1});
  Image out;
  FrameTruth truth;
  sensor.expose(uniform_radiance(cam, 0.8), out, truth);
  EXPECT_DOUBLE_EQ(truth.exposure_s, cam.sensor.exposure_nominal_s * 0.5);
  const double centre = 0.8 * kWhiteLevelDn * 0.5;
  const int w = out.width, h = out.height;
  EXPECT_NEAR(out.data[static_cast<std::size_t>(h / 2) * w + w / 2], centre, 1.0);
  // At a corner r = 1 (to the half diagonal): gain 1 + k1 + k2.
  const double corner = centre * (1 + cam.sensor.vignetting_k1 + cam.sensor.vignetting_k2);
  EXPECT_NEAR(out.data[0], corner, 1.5);
  EXPECT_LT(out.data[0], out.data[static_cast<std::size_t>(h / 2) * w + w / 2]);
}

TEST(SensorEffects, WhiteBalanceScalesChannelsAsRecorded) {
  auto cam = load_camera_config(test::camera_file("picking_colour"), 0.25);
  cam.sensor.read_noise_dn = cam.sensor.shot_noise_dn_per_dn = cam.sensor.black_level_dn = 0;
  cam.sensor.vignetting_k1 = cam.sensor.vignetting_k2 = 0;
  cam.sensor.white_balance_walk_per_sqrt_s = 0.5;
  SensorSimulator sensor(cam, 9);
  for (int i = 0; i < 200; ++i) sensor.advance(0.025);
  Image out;
  FrameTruth truth;
  sensor.expose(uniform_radiance(cam, 0.5), out, truth);
  EXPECT_NE(truth.white_balance[0], 1.0);
  for (int c = 0; c < 3; ++c) {
    const double expected = 0.5 * kWhiteLevelDn * truth.exposure_s / cam.sensor.exposure_nominal_s *
                            truth.white_balance[c];
    EXPECT_NEAR(out.data[c], std::min(255.0, expected), 0.6) << "channel " << c;
    EXPECT_LE(std::abs(std::log(truth.white_balance[c])), cam.sensor.white_balance_max_log + 1e-12);
  }
}

TEST(SensorEffects, ExposureWalkStaysWithinLimits) {
  auto cam = load_camera_config(test::camera_file("landing_bottom"), 0.1);
  cam.sensor.exposure_walk_per_sqrt_s = 3.0;
  SensorSimulator sensor(cam, 5);
  bool moved = false;
  for (int i = 0; i < 2000; ++i) {
    sensor.advance(0.025);
    EXPECT_GE(sensor.exposure_s(), cam.sensor.exposure_min_s);
    EXPECT_LE(sensor.exposure_s(), cam.sensor.exposure_max_s);
    moved |= sensor.exposure_s() != cam.sensor.exposure_nominal_s;
  }
  EXPECT_TRUE(moved);
}

TEST(SensorEffects, SameSeedSameBytesOtherSeedOtherBytes) {
  const auto cam = load_camera_config(test::camera_file("landing_front"), 0.1);
  auto run = [&](std::uint64_t seed) {
    SensorSimulator sensor(cam, seed);
    sensor.advance(0.025);
    Image out;
    FrameTruth truth;
    sensor.expose(uniform_radiance(cam, 0.4), out, truth);
    return out.data;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

}  // namespace
}  // namespace rig::render
