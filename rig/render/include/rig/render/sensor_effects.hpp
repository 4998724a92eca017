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

  double exposure_s() const { return exposure_s_; }
  const std::array<double, 3>& white_balance() const { return white_balance_; }

 private:
  template <int kChannels>
  void expose_impl(const RadianceImage& radiance, Image& out);

  CameraConfig camera_;
  std::mt19937_64 rng_;
  double exposure_s_;
  std::array<double, 3> white_balance_{1, 1, 1};
  std::vector<float> vignette_;     //!< relative gain per pixel
  std::vector<std::int8_t> noise_;  //!< N(0, 1) * kNoiseScale, seeded
  std::uint64_t noise_offset_ = 0;
};

}  // namespace rig::render
