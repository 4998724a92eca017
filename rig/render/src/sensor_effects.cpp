#include "rig/render/sensor_effects.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

namespace rig::render {

namespace {
constexpr float kNoiseScale =
    32.f;  // noise table entries are N(0,1) * 32 in int8 (clipped at 4 sigma)
constexpr double kWhiteLevelDn = 220.0;  // white paper in full sun at the nominal exposure [DN]

// Constants of one row span of the sensor stage.
struct RowSensor {
  float scale[3];  // DN per radiance unit, per channel
  float black, read_var, shot;
  float k1, k2, cx, dy2, inv_half_diag2;
  int x0;            // image column of the span's first pixel
  const float* dx2;  // per image column x: (x - cx)^2 (for expose_row_mono_avx2)
};

// One row span: vignetting (computed), exposure and gain, shot and read noise,
// clamping. Branch-free and cloned for AVX2 so it runs eight lanes at a time.
__attribute__((target_clones("avx2", "default"))) void expose_row_mono(
    const std::uint16_t* __restrict src, std::uint8_t* __restrict dst,
    const std::int8_t* __restrict noise, int w, const RowSensor& p) {
  for (int u = 0; u < w; ++u) {
    const float x = static_cast<float>(p.x0 + u);
    const float r2 = ((x - p.cx) * (x - p.cx) + p.dy2) * p.inv_half_diag2;
    float g = 1.f + r2 * (p.k1 + p.k2 * r2);
    g = g > 0.f ? g : 0.f;
    float v = src[u] * g * p.scale[0] + p.black;
    const float signal = v > 0.f ? v : 0.f;
    v += std::sqrt(p.read_var + p.shot * signal) * (noise[u] * (1.f / kNoiseScale));
    v = v < 0.f ? 0.f : (v > 255.f ? 255.f : v);
    dst[u] = static_cast<std::uint8_t>(v + 0.5f);
  }
}

// expose_row_mono eight pixels at a time, written out with AVX2: the same float operations
// in the same order (no FMA), so the same bytes, in about half the instructions of the
// compiler's vectorisation of it (which blends for the clamps and converts the column
// index per pixel); (x - cx)^2 comes from the frame's table of it per column.
__attribute__((target("avx2"))) void expose_row_mono_avx2(const std::uint16_t* __restrict src,
                                                          std::uint8_t* __restrict dst,
                                                          const std::int8_t* __restrict noise,
                                                          int w, const RowSensor& p) {
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.f);
  const __m256 dy2 = _mm256_set1_ps(p.dy2);
  const __m256 inv_half_diag2 = _mm256_set1_ps(p.inv_half_diag2);
  const __m256 k1 = _mm256_set1_ps(p.k1), k2 = _mm256_set1_ps(p.k2);
  const __m256 scale = _mm256_set1_ps(p.scale[0]), black = _mm256_set1_ps(p.black);
  const __m256 read_var = _mm256_set1_ps(p.read_var), shot = _mm256_set1_ps(p.shot);
  const __m256 noise_step = _mm256_set1_ps(1.f / kNoiseScale), white = _mm256_set1_ps(255.f);
  const __m256 half = _mm256_set1_ps(0.5f);
  int u = 0;
  for (; u + 8 <= w; u += 8) {
    // (x - cx)^2 from the frame's column table: the same floats as computed here.
    const __m256 dx2 = _mm256_loadu_ps(p.dx2 + p.x0 + u);
    const __m256 r2 = _mm256_mul_ps(_mm256_add_ps(dx2, dy2), inv_half_diag2);
    __m256 g = _mm256_add_ps(one, _mm256_mul_ps(r2, _mm256_add_ps(k1, _mm256_mul_ps(k2, r2))));
    g = _mm256_max_ps(g, zero);  // g > 0 ? g : 0
    const __m256 radiance = _mm256_cvtepi32_ps(
        _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(src + u))));
    __m256 v = _mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(radiance, g), scale), black);
    const __m256 signal = _mm256_max_ps(v, zero);
    const __m256 sigma = _mm256_sqrt_ps(_mm256_add_ps(read_var, _mm256_mul_ps(shot, signal)));
    const __m256 n = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_cvtepi8_epi32(_mm_loadl_epi64(
                                       reinterpret_cast<const __m128i*>(noise + u)))),
                                   noise_step);
    v = _mm256_add_ps(v, _mm256_mul_ps(sigma, n));
    // v < 0 ? 0 : min(v, 255); a -0 that max keeps rounds to 0 all the same.
    v = _mm256_min_ps(_mm256_max_ps(v, zero), white);
    const __m256i q = _mm256_cvttps_epi32(_mm256_add_ps(v, half));
    const __m128i q16 = _mm_packus_epi32(_mm256_castsi256_si128(q), _mm256_extracti128_si256(q, 1));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(dst + u), _mm_packus_epi16(q16, q16));
  }
  RowSensor tail = p;
  tail.x0 = p.x0 + u;
  expose_row_mono(src + u, dst + u, noise + u, w - u, tail);
}

__attribute__((target_clones("avx2", "default"))) void expose_row_rgb(
    const std::uint16_t* __restrict src, std::uint8_t* __restrict dst,
    const std::int8_t* __restrict noise, int w, const RowSensor& p) {
  for (int u = 0; u < w; ++u) {
    const float x = static_cast<float>(p.x0 + u);
    const float r2 = ((x - p.cx) * (x - p.cx) + p.dy2) * p.inv_half_diag2;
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
// The steps of a dark table, if it climbs one at a time as the noise grows (it never falls:
// black level plus a positive sigma times the noise, clamped and rounded): where the bytes
// step up and how many steps there are, -1 if it climbs otherwise or too often.
DarkSteps dark_steps(const std::array<std::uint8_t, 256>& table) {
  DarkSteps steps;
  steps.count = 0;
  for (int i = 1; i < 256; ++i) {
    if (table[i] == table[i - 1]) continue;
    if (table[i] != table[i - 1] + 1 || steps.count == DarkSteps::kMax) {
      steps.count = -1;
      return steps;
    }
    steps.first_noise[steps.count++] = static_cast<std::int8_t>(i - 128);
  }
  return steps;
}

// table[noise + 128] for n bytes: the exposure of zero radiance (FrameExposure::dark_).
void lookup_dark(const std::int8_t* __restrict noise, int n, const std::uint8_t* __restrict table,
                 std::uint8_t* __restrict dst) {
  for (int e = 0; e < n; ++e) dst[e] = table[noise[e] + 128];
}

// lookup_dark 32 bytes at a time: the 256-entry table as sixteen 16-entry shuffles, one per
// high nibble of the index. A fisheye frame is half dark pixels; byte by byte their lookup
// cost about as much as the sensor stage of all the others.
__attribute__((target("avx2"))) void lookup_dark_avx2(const std::int8_t* noise, int n,
                                                      const std::uint8_t* table,
                                                      std::uint8_t* dst) {
  __m256i rows[16];
  for (int h = 0; h < 16; ++h) {
    rows[h] = _mm256_broadcastsi128_si256(
        _mm_loadu_si128(reinterpret_cast<const __m128i*>(table + 16 * h)));
  }
  const __m256i low_nibble = _mm256_set1_epi8(0x0f);
  int e = 0;
  for (; e + 32 <= n; e += 32) {
    // noise + 128 as an unsigned byte is the noise byte with its top bit flipped.
    const __m256i index =
        _mm256_xor_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(noise + e)),
                         _mm256_set1_epi8(static_cast<char>(0x80)));
    const __m256i lo = _mm256_and_si256(index, low_nibble);
    const __m256i hi = _mm256_and_si256(_mm256_srli_epi16(index, 4), low_nibble);
    __m256i out = _mm256_setzero_si256();
    for (int h = 0; h < 16; ++h) {
      out = _mm256_or_si256(
          out, _mm256_and_si256(_mm256_shuffle_epi8(rows[h], lo),
                                _mm256_cmpeq_epi8(hi, _mm256_set1_epi8(static_cast<char>(h)))));
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + e), out);
  }
  lookup_dark(noise + e, n - e, table, dst + e);
}

// lookup_dark for a table that climbs in steps of one (DarkSteps): the table's first byte
// plus one for every step the lane's noise reaches, two instructions per step for 32 bytes.
__attribute__((target("avx2"))) void climb_dark_avx2(const std::int8_t* noise, int n,
                                                     const std::uint8_t* table,
                                                     const DarkSteps& steps, std::uint8_t* dst) {
  __m256i below[DarkSteps::kMax];  // a lane reaches step i where its noise is above below[i]
  for (int i = 0; i < steps.count; ++i) {
    below[i] = _mm256_set1_epi8(static_cast<char>(steps.first_noise[i] - 1));
  }
  const __m256i base = _mm256_set1_epi8(static_cast<char>(table[0]));
  int e = 0;
  for (; e + 32 <= n; e += 32) {
    const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(noise + e));
    __m256i out = base;
    for (int i = 0; i < steps.count; ++i) {
      out = _mm256_sub_epi8(out, _mm256_cmpgt_epi8(v, below[i]));  // true lanes are -1
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + e), out);
  }
  lookup_dark(noise + e, n - e, table, dst + e);
}

bool have_avx2() {
  static const bool avx2 = (__builtin_cpu_init(), __builtin_cpu_supports("avx2"));
  return avx2;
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
  const FrameExposure exposure =
      begin_frame(radiance.width, radiance.height, radiance.channels, out, truth);
  const std::size_t row_elements = static_cast<std::size_t>(radiance.width) * radiance.channels;
  for (int y = 0; y < radiance.height; ++y) {
    exposure.expose_span(radiance.data.data() + y * row_elements, 0, y, radiance.width,
                         out.data.data() + y * row_elements);
  }
}

FrameExposure SensorSimulator::begin_frame(int width, int height, int channels, Image& out,
                                           FrameTruth& truth) {
  noise_offset_ = rng_() & ((std::uint64_t{1} << kNoiseTableBits) - 1);
  const bool colour = channels == 3;
  out.width = width;
  out.height = height;
  out.format = colour ? PixelFormat::rgb8 : PixelFormat::mono8;
  out.stride = width * channels;
  out.data.resize(static_cast<std::size_t>(out.stride) * height);

  const auto& s = camera_.sensor;
  FrameExposure e;
  for (int c = 0; c < 3; ++c) {
    const double wb = colour ? white_balance_[c] : 1.0;
    e.scale_[c] = static_cast<float>(kWhiteLevelDn / RadianceImage::kRadianceOne *
                                     (exposure_s_ / s.exposure_nominal_s) * s.gain * wb);
  }
  e.black_ = static_cast<float>(s.black_level_dn);
  e.read_var_ = static_cast<float>(s.read_noise_dn * s.read_noise_dn);
  e.shot_ = static_cast<float>(s.shot_noise_dn_per_dn);
  e.k1_ = static_cast<float>(s.vignetting_k1);
  e.k2_ = static_cast<float>(s.vignetting_k2);
  e.cx_ = static_cast<float>(camera_.lens.cx_px);
  e.cy_ = static_cast<float>(camera_.lens.cy_px);
  e.inv_half_diag2_ = static_cast<float>(4.0 / (double(width) * width + double(height) * height));
  column_dx2_.resize(static_cast<std::size_t>(width));
  for (int x = 0; x < width; ++x) {
    const float dx = static_cast<float>(x) - e.cx_;  // as expose_row_mono computes it
    column_dx2_[x] = dx * dx;
  }
  e.dx2_ = column_dx2_.data();
  e.channels_ = channels;
  e.row_elements_ = static_cast<std::size_t>(width) * channels;
  e.noise_span_ = noise_.size() - e.row_elements_ + 1;
  e.noise_offset_ = noise_offset_;
  e.noise_ = noise_.data();
  // Zero radiance: vignetting scales nothing, so the value is the black level plus noise,
  // computed with expose_row_mono's operations (one 256-pixel row of every noise value).
  std::array<std::uint16_t, 256> zero{};
  std::array<std::int8_t, 256> every_noise{};
  for (int i = 0; i < 256; ++i) every_noise[i] = static_cast<std::int8_t>(i - 128);
  RowSensor dark{};
  dark.scale[0] = e.scale_[0];
  dark.black = e.black_;
  dark.read_var = e.read_var_;
  dark.shot = e.shot_;
  dark.inv_half_diag2 = 0.f;  // gain 1: any finite gain times zero radiance is zero
  expose_row_mono(zero.data(), e.dark_.data(), every_noise.data(), 256, dark);
  e.dark_steps_ = dark_steps(e.dark_);

  truth.exposure_s = exposure_s_;
  truth.gain = s.gain;
  truth.white_balance = colour ? white_balance_ : std::array<double, 3>{1, 1, 1};
  truth.read_noise_dn = s.read_noise_dn;
  truth.shot_noise_dn_per_dn = s.shot_noise_dn_per_dn;
  truth.vignetting_k1 = s.vignetting_k1;
  truth.vignetting_k2 = s.vignetting_k2;
  truth.black_level_dn = s.black_level_dn;
  truth.noise_offset = noise_offset_;
  return e;
}

void FrameExposure::expose_dark_span(int x0, int y, int n, std::uint8_t* dst) const {
  const std::int8_t* noise = noise_ + (noise_offset_ + y * row_elements_) % noise_span_ +
                             static_cast<std::size_t>(x0) * channels_;
  if (have_avx2() && dark_steps_.count >= 0) {
    climb_dark_avx2(noise, n * channels_, dark_.data(), dark_steps_, dst);
  } else if (have_avx2()) {
    lookup_dark_avx2(noise, n * channels_, dark_.data(), dst);
  } else {
    lookup_dark(noise, n * channels_, dark_.data(), dst);
  }
}

void FrameExposure::expose_span(const std::uint16_t* radiance, int x0, int y, int n,
                                std::uint8_t* dst) const {
  RowSensor p{};
  for (int c = 0; c < 3; ++c) p.scale[c] = scale_[c];
  p.black = black_;
  p.read_var = read_var_;
  p.shot = shot_;
  p.k1 = k1_;
  p.k2 = k2_;
  p.cx = cx_;
  p.dy2 = (y - cy_) * (y - cy_);
  p.inv_half_diag2 = inv_half_diag2_;
  p.x0 = x0;
  p.dx2 = dx2_;
  // Each row reads a contiguous stretch of the noise table that does not wrap.
  const std::int8_t* noise = noise_ + (noise_offset_ + y * row_elements_) % noise_span_ +
                             static_cast<std::size_t>(x0) * channels_;
  if (channels_ == 3) {
    expose_row_rgb(radiance, dst, noise, n, p);
  } else {
    if (have_avx2()) {
      expose_row_mono_avx2(radiance, dst, noise, n, p);
    } else {
      expose_row_mono(radiance, dst, noise, n, p);
    }
  }
}

}  // namespace rig::render
