#pragma once
// The sensor between the lens and the bytes: exposure and white balance that
// drift (auto exposure / auto white balance hunting, seeded random walks),
// vignetting, shot and read noise, black level and 8-bit quantisation. Every
// value used for a frame is returned in its FrameTruth, so a recording says
// exactly what the camera did.

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "rig/render/camera_config.hpp"
#include "rig/render/renderer.hpp"

namespace rig::render {

//! An 8-bit image as a camera delivers it.
struct Image {
  int width = 0, height = 0;
  PixelFormat format = PixelFormat::mono8;
  int stride = 0;  //!< bytes per row
  std::vector<std::uint8_t> data;
};

//! The true value of every imperfection in one frame.
struct FrameTruth {
  double exposure_s = 0;                         //!< exposure time used [s]
  double gain = 1;                               //!< analog gain [1]
  std::array<double, 3> white_balance{1, 1, 1};  //!< channel gains (red, green, blue) [1]
  double read_noise_dn = 0;                      //!< read noise sigma [DN]
  double shot_noise_dn_per_dn = 0;               //!< shot noise variance per DN [DN]
  double vignetting_k1 = 0, vignetting_k2 = 0;
  double black_level_dn = 0;
  std::uint64_t noise_offset = 0;  //!< where in the seeded noise table this frame's noise starts
  int glint_pixels = 0;            //!< pixels showing a sun glint
  int motion_blur_samples = 1;     //!< sub-frames averaged (1: no motion blur)
  double occluded_fraction = 0;    //!< share of pixels covered by occlusion faults [1]
  bool frozen = false;             //!< the frame repeats an earlier image (fault)
};

//! Where a table of bytes per noise value steps up by one (sensor_effects.cpp).
struct DarkSteps {
  static constexpr int kMax = 24;               //!< beyond, a lookup by shuffles is as fast
  int count = -1;                               //!< -1: the table is not such a staircase
  std::array<std::int8_t, kMax> first_noise{};  //!< first noise value of each step
};

//! One frame's sensor constants (exposure, gain, white balance, vignetting, noise and
//! where this frame's noise starts), fixed when the frame begins. Exposing the image
//! span by span gives the same bytes as exposing it whole, so the renderer can expose
//! each band of rows while its radiance is still in the L2 cache.
class FrameExposure {
 public:
  //! Exposes `n` pixels of row `y` from column `x0`: `radiance` holds their channels
  //! interleaved, `dst` points at pixel (x0, y) of the image.
  void expose_span(const std::uint16_t* radiance, int x0, int y, int n, std::uint8_t* dst) const;
  //! expose_span for `n` pixels of zero radiance (outside a fisheye's image circle): the
  //! same bytes by a table of the 256 noise values, looked up per pixel.
  void expose_dark_span(int x0, int y, int n, std::uint8_t* dst) const;
  int channels() const { return channels_; }

 private:
  friend class SensorSimulator;
  float scale_[3] = {0, 0, 0};  // DN per radiance unit, per channel
  float black_ = 0, read_var_ = 0, shot_ = 0;
  float k1_ = 0, k2_ = 0, cx_ = 0, cy_ = 0, inv_half_diag2_ = 0;
  int channels_ = 1;
  std::size_t row_elements_ = 0;  // channels per image row
  std::size_t noise_span_ = 1;    // row starts wrap here so a row's noise never wraps
  std::uint64_t noise_offset_ = 0;
  const std::int8_t* noise_ = nullptr;
  const float* dx2_ = nullptr;            // per column x: (x - cx)^2 [px^2]
  std::array<std::uint8_t, 256> dark_{};  // bytes of zero radiance per noise value + 128
  DarkSteps dark_steps_;                  // dark_ as a staircase, for a faster lookup
};

class SensorSimulator {
 public:
  static constexpr int kNoiseTableBits = 22;

  //! `seed` drives exposure and white-balance walks and the noise; same seed, same frames.
  SensorSimulator(const CameraConfig& camera, std::uint64_t seed);

  //! Advances auto exposure and auto white balance by `dt_s`.
  void advance(double dt_s);
  //! Sets exposure and white balance explicitly (tests, scripted scenes).
  void set_state(double exposure_s, const std::array<double, 3>& white_balance);
  //! Turns the radiance into the delivered bytes and fills `truth`'s sensor fields.
  void expose(const RadianceImage& radiance, Image& out, FrameTruth& truth);
  //! Starts a frame of `width` x `height` pixels with `channels` (1 or 3) for exposing span
  //! by span (Renderer::render with a FrameExposure): draws the frame's noise offset as
  //! expose() does, sizes `out` and fills `truth`'s sensor fields. The result refers to
  //! this simulator's noise table.
  FrameExposure begin_frame(int width, int height, int channels, Image& out, FrameTruth& truth);

  double exposure_s() const { return exposure_s_; }
  const std::array<double, 3>& white_balance() const { return white_balance_; }

 private:
  CameraConfig camera_;
  std::mt19937_64 rng_;
  double exposure_s_;
  std::array<double, 3> white_balance_{1, 1, 1};
  std::vector<float> vignette_;     //!< relative gain per pixel
  std::vector<std::int8_t> noise_;  //!< N(0, 1) * kNoiseScale, seeded
  std::vector<float> column_dx2_;   //!< per image column x: (x - cx)^2, for the frame's exposure
  std::uint64_t noise_offset_ = 0;
};

}  // namespace rig::render
