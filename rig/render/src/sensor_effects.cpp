#include "rig/render/sensor_effects.hpp"

#include <algorithm>
#include <cmath>

namespace rig::render {

namespace {
constexpr float kNoiseScale =
    32.f;  // noise table entries are N(0,1) * 32 in int8 (clipped at 4 sigma)
constexpr int kSigmaTableDn = 1024;      // signal range of the sigma table [DN]
constexpr double kWhiteLevelDn = 220.0;  // white paper in full sun at the nominal exposure [DN]
}  // namespace

SensorSimulator::SensorSimulator(const CameraConfig& camera, std::uint64_t seed)
    : camera_(camera), rng_(seed), exposure_s_(camera.sensor.exposure_nominal_s) {
  const auto& lens = camera_.lens;
  const int w = lens.width_px, h = lens.height_px;
  vignette_.resize(static_cast<std::size_t>(w) * h);
  const double half_diag2 = (w * w + h * h) / 4.0;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const double r2 =
          ((u - lens.cx_px) * (u - lens.cx_px) + (v - lens.cy_px) * (v - lens.cy_px)) / half_diag2;
      const double g =
          1.0 + camera_.sensor.vignetting_k1 * r2 + camera_.sensor.vignetting_k2 * r2 * r2;
      vignette_[static_cast<std::size_t>(v) * w + u] = static_cast<float>(std::max(0.0, g));
    }
  }
  noise_.resize(std::size_t{1} << kNoiseTableBits);
  std::normal_distribution<float> normal(0.f, 1.f);
  for (auto& n : noise_) {
    n = static_cast<std::int8_t>(std::clamp(std::lround(normal(rng_) * kNoiseScale), -127L, 127L));
  }
  sigma_of_dn_.resize(kSigmaTableDn);
  for (int s = 0; s < kSigmaTableDn; ++s) {
    const double var = camera_.sensor.read_noise_dn * camera_.sensor.read_noise_dn +
                       camera_.sensor.shot_noise_dn_per_dn * s;
    sigma_of_dn_[s] = static_cast<float>(std::sqrt(var) / kNoiseScale);
  }
}

void SensorSimulator::advance(double dt_s) {
  const auto& s = camera_.sensor;
  std::normal_distribution<double> normal(0.0, 1.0);
  const double root_dt = std::sqrt(std::max(0.0, dt_s));
  const double log_e = std::log(exposure_s_) + s.exposure_walk_per_sqrt_s * root_dt * normal(rng_);
  exposure_s_ = std::clamp(std::exp(log_e), s.exposure_min_s, s.exposure_max_s);
  if (camera_.format == PixelFormat::rgb8) {
    // Green is the reference; red and blue wander.
    for (int c : {0, 2}) {
      const double lg = std::clamp(
          std::log(white_balance_[c]) + s.white_balance_walk_per_sqrt_s * root_dt * normal(rng_),
          -s.white_balance_max_log, s.white_balance_max_log);
      white_balance_[c] = std::exp(lg);
    }
  }
}

void SensorSimulator::set_state(double exposure_s, const std::array<double, 3>& white_balance) {
  exposure_s_ = exposure_s;
  white_balance_ = white_balance;
}

void SensorSimulator::expose(const RadianceImage& radiance, Image& out, FrameTruth& truth) {
  noise_offset_ = rng_() & ((std::uint64_t{1} << kNoiseTableBits) - 1);
  if (radiance.channels == 3) {
    expose_impl<3>(radiance, out);
  } else {
    expose_impl<1>(radiance, out);
  }
  const auto& s = camera_.sensor;
  truth.exposure_s = exposure_s_;
  truth.gain = s.gain;
  truth.white_balance = radiance.channels == 3 ? white_balance_ : std::array<double, 3>{1, 1, 1};
  truth.read_noise_dn = s.read_noise_dn;
  truth.shot_noise_dn_per_dn = s.shot_noise_dn_per_dn;
  truth.vignetting_k1 = s.vignetting_k1;
  truth.vignetting_k2 = s.vignetting_k2;
  truth.black_level_dn = s.black_level_dn;
  truth.noise_offset = noise_offset_;
}

template <int kChannels>
void SensorSimulator::expose_impl(const RadianceImage& radiance, Image& out) {
  const int w = radiance.width, h = radiance.height;
  out.width = w;
  out.height = h;
  out.format = kChannels == 3 ? PixelFormat::rgb8 : PixelFormat::mono8;
  out.stride = w * kChannels;
  out.data.resize(static_cast<std::size_t>(out.stride) * h);
  const auto& s = camera_.sensor;
  float scale[3];
  for (int c = 0; c < kChannels; ++c) {
    const double wb = kChannels == 3 ? white_balance_[c] : 1.0;
    scale[c] = static_cast<float>(kWhiteLevelDn / RadianceImage::kRadianceOne *
                                  (exposure_s_ / s.exposure_nominal_s) * s.gain * wb);
  }
  const float black = static_cast<float>(s.black_level_dn);
  const std::size_t mask = (std::size_t{1} << kNoiseTableBits) - 1;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const std::uint16_t* src = radiance.data.data();
  std::uint8_t* dst = out.data.data();
  std::size_t k = noise_offset_;
  for (std::size_t i = 0; i < n; ++i) {
    const float g = vignette_[i];
    for (int c = 0; c < kChannels; ++c, ++k) {
      float v = src[i * kChannels + c] * g * scale[c] + black;
      const int si = std::min(static_cast<int>(v), kSigmaTableDn - 1);
      v += sigma_of_dn_[si] * noise_[k & mask];
      dst[i * kChannels + c] = static_cast<std::uint8_t>(std::clamp(v + 0.5f, 0.f, 255.f));
    }
  }
}

}  // namespace rig::render
