#include "rig/render/sensor_effects.hpp"

#include <algorithm>
#include <cmath>

namespace rig::render {

namespace {
constexpr float kNoiseScale =
    32.f;  // noise table entries are N(0,1) * 32 in int8 (clipped at 4 sigma)
constexpr double kWhiteLevelDn = 220.0;  // white paper in full sun at the nominal exposure [DN]

// Per-row constants of the sensor stage.
struct RowSensor {
  float scale[3];  // DN per radiance unit, per channel
  float black, read_var, shot;
  float k1, k2, cx, dy2, inv_half_diag2;
};

// One row: vignetting (computed), exposure and gain, shot and read noise,
// clamping. Branch-free and cloned for AVX2 so it runs eight lanes at a time.
__attribute__((target_clones("avx2", "default"))) void expose_row_mono(
    const std::uint16_t* __restrict src, std::uint8_t* __restrict dst,
    const std::int8_t* __restrict noise, int w, const RowSensor& p) {
  for (int u = 0; u < w; ++u) {
    const float r2 = ((u - p.cx) * (u - p.cx) + p.dy2) * p.inv_half_diag2;
    float g = 1.f + r2 * (p.k1 + p.k2 * r2);
    g = g > 0.f ? g : 0.f;
    float v = src[u] * g * p.scale[0] + p.black;
    const float signal = v > 0.f ? v : 0.f;
    v += std::sqrt(p.read_var + p.shot * signal) * (noise[u] * (1.f / kNoiseScale));
    v = v < 0.f ? 0.f : (v > 255.f ? 255.f : v);
    dst[u] = static_cast<std::uint8_t>(v + 0.5f);
  }
}

__attribute__((target_clones("avx2", "default"))) void expose_row_rgb(
    const std::uint16_t* __restrict src, std::uint8_t* __restrict dst,
    const std::int8_t* __restrict noise, int w, const RowSensor& p) {
  for (int u = 0; u < w; ++u) {
    const float r2 = ((u - p.cx) * (u - p.cx) + p.dy2) * p.inv_half_diag2;
    float g = 1.f + r2 * (p.k1 + p.k2 * r2);
    g = g > 0.f ? g : 0.f;
    for (int c = 0; c < 3; ++c) {
      const int e = 3 * u + c;
      float v = src[e] * g * p.scale[c] + p.black;
      const float signal = v > 0.f ? v : 0.f;
      v += std::sqrt(p.read_var + p.shot * signal) * (noise[e] * (1.f / kNoiseScale));
      v = v < 0.f ? 0.f : (v > 255.f ? 255.f : v);
      dst[e] = static_cast<std::uint8_t>(v + 0.5f);
    }
  }
}
}  // namespace

SensorSimulator::SensorSimulator(const CameraConfig& camera, std::uint64_t seed)
    : camera_(camera), rng_(seed), exposure_s_(camera.sensor.exposure_nominal_s) {
  noise_.resize(std::size_t{1} << kNoiseTableBits);
  std::normal_distribution<float> normal(0.f, 1.f);
  for (auto& n : noise_) {
    n = static_cast<std::int8_t>(std::clamp(std::lround(normal(rng_) * kNoiseScale), -127L, 127L));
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
  const std::size_t table = std::size_t{1} << kNoiseTableBits;
  const std::size_t row_elements = static_cast<std::size_t>(w) * kChannels;
  RowSensor p{};
  for (int c = 0; c < 3; ++c) p.scale[c] = scale[c < kChannels ? c : 0];
  p.black = black;
  p.read_var = static_cast<float>(s.read_noise_dn * s.read_noise_dn);
  p.shot = static_cast<float>(s.shot_noise_dn_per_dn);
  p.k1 = static_cast<float>(s.vignetting_k1);
  p.k2 = static_cast<float>(s.vignetting_k2);
  p.cx = static_cast<float>(camera_.lens.cx_px);
  p.inv_half_diag2 = static_cast<float>(4.0 / (double(w) * w + double(h) * h));
  const float cy = static_cast<float>(camera_.lens.cy_px);
  for (int y = 0; y < h; ++y) {
    const std::uint16_t* src = radiance.data.data() + y * row_elements;
    std::uint8_t* dst = out.data.data() + y * row_elements;
    // Each row reads a contiguous stretch of the noise table that does not wrap.
    const std::int8_t* row_noise =
        noise_.data() + (noise_offset_ + y * row_elements) % (table - row_elements + 1);
    p.dy2 = (y - cy) * (y - cy);
    if constexpr (kChannels == 3) {
      expose_row_rgb(src, dst, row_noise, w, p);
    } else {
      expose_row_mono(src, dst, row_noise, w, p);
    }
  }
}

}  // namespace rig::render
