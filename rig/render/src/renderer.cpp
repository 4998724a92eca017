#include "rig/render/renderer.hpp"

#include <immintrin.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "rig/render/sensor_effects.hpp"

namespace rig::render {

namespace {
constexpr int kMaxPrimitivesPerTile = 24;  // beyond this a tile tests every primitive
constexpr std::uint8_t kAllPrimitives = 255;
constexpr float kConeMarginRad = 1e-3f;    // numerical slack on the tile cones
constexpr float kMinDownRay = 1e-6f;       // rays this close to horizontal never reach the ground
constexpr float kVerticalSkyShare = 0.5f;  // a wall sees half the sky a horizontal surface sees
constexpr int kMaxSandLevels = 16;         // two vectors of level starts (a level is 8 x 8 or more)

std::uint16_t to_radiance(float relative) {
  const float v = relative * RadianceImage::kRadianceOne;
  return static_cast<std::uint16_t>(std::clamp(v + 0.5f, 0.0f, 65535.0f));
}

// Where mip level L of a size x size texture starts in SandTexture's flat mip chains (and
// in mono_blocked): 4 (size^2 - (size >> L)^2) / 3.
int sand_level_start(int size, int level) {
  const int side = size >> level;
  return (size * size - side * side) / 3 * 4;
}

// Constants of the per-row ground pass.
struct GroundPassInput {
  float r[9];             // world <- optical rotation, row-major
  float ox, oy, oz;       // camera position [m]
  float max_range;        // beyond: no ground [m]
  float footprint_scale;  // pixel angle over the sand texel size [1/m]
  float sand_inv_texel, mark_inv_texel;
  int mark_origin_x, mark_origin_y;
  int sand_mask, sand_bits, top_level;
  int level_start[kMaxSandLevels];  // where each mip level starts in the flat chains
};

// One row of the ground pass's outputs, as the shading reads them.
struct GroundPassRow {
  const float *dx, *dy, *dz;
  const float* t;              // ground hit distance; infinity for none
  const int* sand;             // texel index in mono_blocked (mono) or in rgb_flat (colour)
  const int *mark_x, *mark_y;  // marking texel from the grid's corner
};

// Outputs of the ground pass for a whole tile of rays (rows of kTileWidth): one call per
// tile rather than per row saves setting up its constants sixteen times.
struct GroundPassTile {
  float dx[Renderer::kTilePixels], dy[Renderer::kTilePixels], dz[Renderer::kTilePixels];
  float t[Renderer::kTilePixels];
  int sand[Renderer::kTilePixels];
  int mark_x[Renderer::kTilePixels], mark_y[Renderer::kTilePixels];
  GroundPassRow row(int y) const {
    const int o = y * Renderer::kTileWidth;
    return {dx + o, dy + o, dz + o, t + o, sand + o, mark_x + o, mark_y + o};
  }
};

using Float8 = float __attribute__((vector_size(32)));
using Int8 = std::int32_t __attribute__((vector_size(32)));

// Floors of eight lanes for texel indices. kRound: by rounding down, which the AVX2
// variant compiles to vroundps (two instructions with the conversion instead of four);
// else by truncation, minus one where that rounded up (negative values). The two agree
// for every value above -2^31 (below, truncation wraps): texel coordinates are far
// inside, the ground being within max_ground_range_m of the camera.
template <bool kRound>
__attribute__((always_inline)) inline void floor_lanes(const Float8& v, Int8& out) {
  if constexpr (kRound) {
    Float8 down;
    for (int i = 0; i < 8; ++i) down[i] = __builtin_floorf(v[i]);
    out = __builtin_convertvector(down, Int8);
  } else {
    out = __builtin_convertvector(v, Int8);
    out += v < __builtin_convertvector(out, Float8);  // true lanes are -1
  }
}

// Rotates the rays and intersects them with the ground, choosing each pixel's
// sand texel and mip level, eight lanes at a time with GCC's vector extensions
// (auto-vectorisation gives up on this loop); inlined into an AVX2 variant and a portable
// one (SSE2 pairs). The tile arrays are padded to a multiple of eight. Mono shading reads
// the texel in mono_blocked, colour in rgb_flat: each gets only its index. kMarks false
// leaves out the marking texels, for tiles where no paint can show.
template <bool kMono, bool kMarks, bool kRound, bool kFewLevels>
__attribute__((always_inline)) inline void ground_pass(int m, const float* __restrict rx,
                                                       const float* __restrict ry,
                                                       const float* __restrict rz,
                                                       const GroundPassInput& in,
                                                       GroundPassTile& __restrict out) {
  const float inf = std::numeric_limits<float>::infinity();
  const Float8 zero8 = {};
  Int8 starts_low, starts_high;  // the level starts as a 16-entry table in two vectors
  std::memcpy(&starts_low, in.level_start, sizeof starts_low);
  std::memcpy(&starts_high, in.level_start + 8, sizeof starts_high);
  const bool above = in.oz > 0.f;
  for (int k = 0; k < m; k += 8) {
    Float8 x, y, z;
    std::memcpy(&x, rx + k, sizeof x);
    std::memcpy(&y, ry + k, sizeof y);
    std::memcpy(&z, rz + k, sizeof z);
    const Float8 dx = in.r[0] * x + in.r[1] * y + in.r[2] * z;
    const Float8 dy = in.r[3] * x + in.r[4] * y + in.r[5] * z;
    const Float8 dz = in.r[6] * x + in.r[7] * y + in.r[8] * z;
    const Float8 down = -dz > kMinDownRay ? -dz : zero8 + kMinDownRay;
    const Float8 t_hit = in.oz / down;
    const Int8 ground = (dz < -kMinDownRay) & (t_hit <= in.max_range) & (above ? -1 : 0);
    // Texel arithmetic runs for every lane (clamped finite); the distance says if it hit.
    const Float8 tc = t_hit < in.max_range ? t_hit : zero8 + in.max_range;
    const Float8 gx = in.ox + tc * dx, gy = in.oy + tc * dy;
    const Float8 t = ground ? t_hit : zero8 + inf;
    std::memcpy(out.dx + k, &dx, sizeof dx);
    std::memcpy(out.dy + k, &dy, sizeof dy);
    std::memcpy(out.dz + k, &dz, sizeof dz);
    std::memcpy(out.t + k, &t, sizeof t);
    // Footprint in texels: distance times pixel angle, stretched by the grazing angle.
    // 1/sqrt(down) to about 0.2 % (one Newton step on the classic bit-level guess):
    // enough to pick a mip level.
    Float8 r = __builtin_bit_cast(Float8, 0x5f3759df - (__builtin_bit_cast(Int8, down) >> 1));
    r = r * (1.5f - 0.5f * down * r * r);
    const Float8 footprint = tc * in.footprint_scale * r;
    const Int8 exponent = ((__builtin_bit_cast(Int8, footprint) >> 23) & 0xff) - 127;
    const Int8 level =
        exponent < 0 ? Int8{} : (exponent > in.top_level ? Int8{} + in.top_level : exponent);
    // Floors: truncation, minus one where that rounded up (negative values).
    const Float8 sxf = gx * in.sand_inv_texel, syf = gy * in.sand_inv_texel;
    Int8 sx, sy;
    floor_lanes<kRound>(sxf, sx);
    floor_lanes<kRound>(syf, sy);
    const Int8 lmask = in.sand_mask >> level;
    // A table lookup (one or two vpermd with AVX2), not the vector division by 3 of the formula.
    const Int8 level_start = kFewLevels ? __builtin_shuffle(starts_low, level)
                                        : __builtin_shuffle(starts_low, starts_high, level);
    const Int8 tx = (sx >> level) & lmask, ty = (sy >> level) & lmask;
    const Int8 side_bits = in.sand_bits - level;
    Int8 sand;
    if constexpr (kMono) {  // SandTexture::blocked_offset, lane by lane
      constexpr int kB = SandTexture::kBlockBits, kBMask = (1 << kB) - 1;
      const Int8 block = ((ty >> kB) << (side_bits - kB)) + (tx >> kB);
      sand = level_start + (block << (2 * kB)) + ((ty & kBMask) << kB) + (tx & kBMask);
    } else {
      sand = level_start + (ty << side_bits) + tx;
    }
    std::memcpy(out.sand + k, &sand, sizeof sand);
    if constexpr (!kMarks) continue;
    const Float8 mxf = gx * in.mark_inv_texel, myf = gy * in.mark_inv_texel;
    Int8 mx, my;
    floor_lanes<kRound>(mxf, mx);
    floor_lanes<kRound>(myf, my);
    mx -= in.mark_origin_x;
    my -= in.mark_origin_y;
    std::memcpy(out.mark_x + k, &mx, sizeof mx);
    std::memcpy(out.mark_y + k, &my, sizeof my);
  }
}

using GroundPassFunction = void (*)(int m, const float* rx, const float* ry, const float* rz,
                                    const GroundPassInput& in, GroundPassTile& out);

template <bool kMono, bool kMarks>
__attribute__((target("avx2"))) void ground_pass_avx2(int m, const float* __restrict rx,
                                                      const float* __restrict ry,
                                                      const float* __restrict rz,
                                                      const GroundPassInput& in,
                                                      GroundPassTile& __restrict out) {
  if (in.top_level < 8) {  // one vpermd finds the level's start
    ground_pass<kMono, kMarks, true, true>(m, rx, ry, rz, in, out);
  } else {
    ground_pass<kMono, kMarks, true, false>(m, rx, ry, rz, in, out);
  }
}

template <bool kMono, bool kMarks>
void ground_pass_portable(int m, const float* __restrict rx, const float* __restrict ry,
                          const float* __restrict rz, const GroundPassInput& in,
                          GroundPassTile& __restrict out) {
  ground_pass<kMono, kMarks, false, false>(m, rx, ry, rz, in, out);
}

// The ground pass for `channels` with or without the marking texels.
GroundPassFunction ground_pass_for(int channels, bool marks, bool avx2) {
  if (channels == 3 && marks)
    return avx2 ? ground_pass_avx2<false, true> : ground_pass_portable<false, true>;
  if (channels == 3)
    return avx2 ? ground_pass_avx2<false, false> : ground_pass_portable<false, false>;
  if (marks) return avx2 ? ground_pass_avx2<true, true> : ground_pass_portable<true, true>;
  return avx2 ? ground_pass_avx2<true, false> : ground_pass_portable<true, false>;
}

// A facet mirrors the sun into the camera when its normal is near the half vector
// between the sun and the direction back to the camera; returns 1 if it brightened the pixel.
template <int kChannels>
int shade_glint(const Eigen::Vector3f& normal, const Eigen::Vector3f& sun, float dx, float dy,
                float dz, float cos_glint, float glint_radiance, std::uint16_t* px) {
  const float hx = sun.x() - dx, hy = sun.y() - dy, hz = sun.z() - dz;
  const float cos_h = (hx * normal.x() + hy * normal.y() + hz * normal.z()) /
                      std::sqrt(hx * hx + hy * hy + hz * hz);
  if (cos_h < cos_glint) return 0;
  const std::uint16_t value = to_radiance(glint_radiance * (cos_h - cos_glint) / (1.f - cos_glint));
  bool brighter = false;
  for (int c = 0; c < kChannels; ++c) {
    brighter |= value > px[c];
    px[c] = std::max(px[c], value);
  }
  return brighter ? 1 : 0;
}

// What the ground looks like this frame, for the per-pixel shading.
struct GroundShading {
  const std::uint8_t* sand_mono;          // SandTexture::mono_blocked
  const int* level_start;                 // per mip level: its start in the chains
  int sand_levels, sand_bits;             // mip levels; log2 of level 0's side
  const std::uint32_t* sand_rgb;          // SandTexture::rgb_flat
  std::uint32_t sand_scale;               // sand texel byte -> radiance, in 1/256 steps
  const std::uint8_t* const* mark_tiles;  // marking grid tiles (null: no paint)
  const std::int32_t* mark_slot;          // per grid tile: its slot in mark_texels, 0 for none
  const std::int32_t* painted_before;     // per grid corner (x, y): painted tiles left of x
                                          // and above y, (mark_tiles_x + 1) per row
  const std::uint8_t* mark_texels;        // painted tiles one after another; slot 0 is bare
  unsigned mark_tiles_x, mark_tiles_y;
  const std::uint16_t (*palette)[3];  // radiance per paint index
  std::uint16_t sky[3];               // radiance of the sky
  const Eigen::Vector3f* facet_normals;
  Eigen::Vector3f sun;
  float cos_glint, glint_radiance;
};

// The index in the flat mip chains (SandTexture::mono_flat) of a texel given by its index
// in mono_blocked: a mono facet's id is hashed from it. Only facet texels need it.
std::uint32_t flat_index(const GroundShading& s, int blocked) {
  int level = 0;
  while (level + 1 < s.sand_levels && blocked >= s.level_start[level + 1]) ++level;
  constexpr int kB = SandTexture::kBlockBits, kBMask = (1 << kB) - 1;
  const int offset = blocked - s.level_start[level];
  const int side_bits = s.sand_bits - level;
  const int block = offset >> (2 * kB);
  const int x = ((block & ((1 << (side_bits - kB)) - 1)) << kB) | (offset & kBMask);
  const int y = ((block >> (side_bits - kB)) << kB) | ((offset >> kB) & kBMask);
  return static_cast<std::uint32_t>(s.level_start[level] + (y << side_bits) + x);
}

// Whether a ray within a cone (world frame: unit axis, sine of the half angle) can reach a
// painted marking tile on the ground: the painted tiles within the bounds of the cone's
// footprint, counted with a summed-area table. The footprint is bounded exactly: the ground
// x of a ray d is ox + oz f with f = d_x / -d_z, and f is extreme on the two planes
// d_x + f d_z = 0 tangent to the cone, where (a_x + f a_z)^2 = sin^2 (1 + f^2); likewise y.
// A cone that reaches the horizon may show paint anywhere.
bool may_show_paint(const GroundShading& s, const GroundPassInput& in, const Eigen::Vector3d& a,
                    double sin_half) {
  if (s.mark_tiles_x == 0 || s.mark_tiles_y == 0 || !(in.oz > 0.f)) return false;
  constexpr double kHorizonMargin = 1e-3, kSlack = 1e-4;  // relative slack over float error
  const double s2 = sin_half * sin_half, denominator = a.z() * a.z() - s2;
  if (!(-a.z() > sin_half + kHorizonMargin)) return true;
  int lo[2], hi[2];  // marking tiles, as the ground pass's texels shifted down
  for (int axis = 0; axis < 2; ++axis) {
    const double ai = a[axis], root = sin_half * std::sqrt(ai * ai + a.z() * a.z() - s2);
    const double f_lo = (-ai * a.z() - root) / denominator;
    const double f_hi = (-ai * a.z() + root) / denominator;
    const double o = axis == 0 ? in.ox : in.oy;
    const int origin = axis == 0 ? in.mark_origin_x : in.mark_origin_y;
    const double g_lo = o + in.oz * (f_lo - kSlack * (1.0 + std::abs(f_lo)));
    const double g_hi = o + in.oz * (f_hi + kSlack * (1.0 + std::abs(f_hi)));
    constexpr double kFar = 1e9;  // texels; keeps the casts defined
    const double t_lo =
        std::clamp(std::floor(g_lo * in.mark_inv_texel) - 1.0 - origin, -kFar, kFar);
    const double t_hi =
        std::clamp(std::floor(g_hi * in.mark_inv_texel) + 1.0 - origin, -kFar, kFar);
    lo[axis] = static_cast<int>(t_lo) >> MarkingMap::kTileShift;  // arithmetic shifts: floors
    hi[axis] = (static_cast<int>(t_hi) >> MarkingMap::kTileShift) + 1;
  }
  const int x0 = std::max(0, lo[0]), y0 = std::max(0, lo[1]);
  const int x1 = std::min(static_cast<int>(s.mark_tiles_x), hi[0]);
  const int y1 = std::min(static_cast<int>(s.mark_tiles_y), hi[1]);
  if (x0 >= x1 || y0 >= y1) return false;
  const std::size_t row = s.mark_tiles_x + 1;
  const std::int32_t* p = s.painted_before;
  return p[y1 * row + x1] - p[y0 * row + x1] - p[y1 * row + x0] + p[y0 * row + x0] > 0;
}

// The glint of lane k's mono facet texel over the sand radiance in px; returns 1 if it
// brightened the pixel.
int shade_mono_facet(const GroundShading& s, const GroundPassRow& g, int k, std::uint16_t* px) {
  const unsigned facet = SandTexture::mono_facet_id(flat_index(s, g.sand[k]));
  return shade_glint<1>(s.facet_normals[facet], s.sun, g.dx[k], g.dy[k], g.dz[k], s.cos_glint,
                        s.glint_radiance, px);
}

// Paint index (0: none) of lane k's marking texel.
std::uint8_t paint_at(const GroundShading& s, const GroundPassRow& g, int k) {
  constexpr int kShift = MarkingMap::kTileShift, kMask = (1 << kShift) - 1;
  const unsigned mtx = static_cast<unsigned>(g.mark_x[k]) >> kShift;
  const unsigned mty = static_cast<unsigned>(g.mark_y[k]) >> kShift;
  if (mtx >= s.mark_tiles_x || mty >= s.mark_tiles_y) return 0;  // unsigned: negatives fail too
  const std::uint8_t* t = s.mark_tiles[mty * s.mark_tiles_x + mtx];
  return t ? t[((g.mark_y[k] & kMask) << kShift) + (g.mark_x[k] & kMask)] : 0;
}

// Shades lane k's ground hit: paint where the marking grid has it, else sand (and its
// glint). Adds the glint to `glints`.
template <int kChannels>
Label shade_ground(const GroundShading& s, const GroundPassRow& g, int k, std::uint16_t* px,
                   int& glints) {
  if (const std::uint8_t paint = paint_at(s, g, k)) {
    for (int c = 0; c < kChannels; ++c) px[c] = s.palette[paint][c];
    return Label::marking;
  }
  if constexpr (kChannels == 1) {
    const std::uint8_t texel = s.sand_mono[g.sand[k]];
    px[0] = static_cast<std::uint16_t>(((texel & 0xFEu) * s.sand_scale) >> 8);
    if (texel & 1u) glints += shade_mono_facet(s, g, k, px);
  } else {
    const std::uint32_t texel = s.sand_rgb[g.sand[k]];
    for (int c = 0; c < 3; ++c) {
      px[c] = static_cast<std::uint16_t>((((texel >> (8 * c)) & 0xffu) * s.sand_scale) >> 8);
    }
    if (const unsigned facet = texel >> 24) {
      glints += shade_glint<3>(s.facet_normals[facet], s.sun, g.dx[k], g.dy[k], g.dz[k],
                               s.cos_glint, s.glint_radiance, px);
    }
  }
  return Label::ground;
}

// Shades lane k of a row no primitive can reach: outside the lens, sky or ground.
template <int kChannels>
Label shade_unobstructed(const GroundShading& s, const GroundPassRow& g, const std::uint8_t* valid,
                         int k, std::uint16_t* px, int& glints) {
  if (!valid[k]) {
    for (int c = 0; c < kChannels; ++c) px[c] = 0;
    return Label::outside_lens;
  }
  if (!(g.t[k] < std::numeric_limits<float>::infinity())) {
    for (int c = 0; c < kChannels; ++c) px[c] = s.sky[c];
    return Label::sky;
  }
  return shade_ground<kChannels>(s, g, k, px, glints);
}

// Paint indices (one byte per lane) of group k from the lanes' marking slots; lanes off
// the grid or on bare tiles have slot 0, whose texels are all 0.
__attribute__((target("avx2"))) std::uint64_t paint_bytes_avx2(const GroundShading& s,
                                                               const GroundPassRow& g, int k,
                                                               __m256i slot) {
  constexpr int kShift = MarkingMap::kTileShift;
  const __m256i mask = _mm256_set1_epi32((1 << kShift) - 1);
  const __m256i mx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(g.mark_x + k));
  const __m256i my = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(g.mark_y + k));
  const __m256i texel =
      _mm256_add_epi32(_mm256_slli_epi32(slot, 2 * kShift),
                       _mm256_or_si256(_mm256_slli_epi32(_mm256_and_si256(my, mask), kShift),
                                       _mm256_and_si256(mx, mask)));
  alignas(32) std::int32_t index[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(index), texel);
  std::uint64_t bytes = 0;
  for (int j = 0; j < 8; ++j) bytes |= std::uint64_t{s.mark_texels[index[j]]} << (8 * j);
  return bytes;
}

// Mono radiance of each lane's paint index (one byte per lane).
__attribute__((target("avx2"))) __m256i palette_avx2(const GroundShading& s,
                                                     std::uint64_t paint_bytes) {
  alignas(32) std::int32_t radiance[8];
  for (int j = 0; j < 8; ++j) radiance[j] = s.palette[(paint_bytes >> (8 * j)) & 0xffu][0];
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(radiance));
}

// The sand texels of eight lanes, one per 32-bit lane. Scalar loads: Zen 3 runs these faster
// than a gather. Each goes straight into its byte (no shift and or per byte), in two chains
// of four that overlap. Every index is within the texture (the ground pass masks and clamps
// it), so no lane is skipped.
__attribute__((target("avx2"))) __m256i sand_texels_avx2(const std::uint8_t* sand,
                                                         const int* index) {
  __m128i lo = _mm_cvtsi32_si128(sand[index[0]]);
  __m128i hi = _mm_cvtsi32_si128(sand[index[4]]);
  lo = _mm_insert_epi8(lo, sand[index[1]], 1);
  hi = _mm_insert_epi8(hi, sand[index[5]], 1);
  lo = _mm_insert_epi8(lo, sand[index[2]], 2);
  hi = _mm_insert_epi8(hi, sand[index[6]], 2);
  lo = _mm_insert_epi8(lo, sand[index[3]], 3);
  hi = _mm_insert_epi8(hi, sand[index[7]], 3);
  return _mm256_cvtepu8_epi32(_mm_unpacklo_epi32(lo, hi));
}

// Paint indices (one byte per lane) of group k's ground lanes.
__attribute__((target("avx2"))) std::uint64_t group_paint_avx2(const GroundShading& s,
                                                               const GroundPassRow& g, int k,
                                                               __m256i hit_ground) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256i tiles_x = _mm256_set1_epi32(static_cast<int>(s.mark_tiles_x));
  const __m256i tiles_y = _mm256_set1_epi32(static_cast<int>(s.mark_tiles_y));
  const __m256i mtx = _mm256_srli_epi32(
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(g.mark_x + k)), MarkingMap::kTileShift);
  const __m256i mty = _mm256_srli_epi32(
      _mm256_loadu_si256(reinterpret_cast<const __m256i*>(g.mark_y + k)), MarkingMap::kTileShift);
  const __m256i in_grid = _mm256_and_si256(
      hit_ground,
      _mm256_and_si256(_mm256_cmpgt_epi32(tiles_x, mtx), _mm256_cmpgt_epi32(tiles_y, mty)));
  const __m256i tile = _mm256_add_epi32(_mm256_mullo_epi32(mty, tiles_x), mtx);
  // Usually all eight lanes are in one marking tile (1.28 m): then one slot says it all.
  const int in_bits = _mm256_movemask_ps(_mm256_castsi256_ps(in_grid));
  const int same_tile_bits = _mm256_movemask_ps(
      _mm256_castsi256_ps(_mm256_cmpeq_epi32(tile, _mm256_permutevar8x32_epi32(tile, zero))));
  __m256i slot = zero;
  if (in_bits == 0xff && same_tile_bits == 0xff) {
    slot = _mm256_set1_epi32(s.mark_slot[_mm256_cvtsi256_si32(tile)]);
  } else if (in_bits != 0) {
    slot = _mm256_mask_i32gather_epi32(zero, s.mark_slot, tile, in_grid, 4);
  }
  return _mm256_testz_si256(slot, slot) ? 0 : paint_bytes_avx2(s, g, k, slot);
}

// A mono row no primitive can reach, eight lanes at a time with AVX2: outside the lens,
// sky, paint and sand, then the glints of facet lanes one by one; a row's tail goes
// through shade_unobstructed. The bytes are those of the portable path.
// kPaint false: the caller knows that no lane of the row is on a painted marking tile.
// Returns the glint count.
template <bool kPaint>
__attribute__((target("avx2"), always_inline)) inline int shade_unobstructed_row_mono_avx2(
    int m, const GroundShading& s, const GroundPassRow& g, const std::uint8_t* valid,
    std::uint16_t* dst, Label* labels) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256 inf = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  const __m256i sand_scale = _mm256_set1_epi32(static_cast<int>(s.sand_scale));
  const __m256i sky = _mm256_set1_epi32(s.sky[0]);
  int glints = 0;
  int k = 0;
  for (; k + 8 <= m; k += 8) {
    std::uint64_t valid_bytes;
    std::memcpy(&valid_bytes, valid + k, sizeof valid_bytes);
    const __m256i lane_valid = _mm256_cmpgt_epi32(
        _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(valid_bytes))), zero);
    const __m256i hit_ground = _mm256_and_si256(
        lane_valid, _mm256_castps_si256(_mm256_cmp_ps(_mm256_loadu_ps(g.t + k), inf, _CMP_LT_OQ)));
    const std::uint64_t paint_bytes = kPaint ? group_paint_avx2(s, g, k, hit_ground) : 0;
    const __m256i paint =
        _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(paint_bytes)));
    const __m256i has_paint = _mm256_cmpgt_epi32(paint, zero);
    const __m256i texel = sand_texels_avx2(s.sand_mono, g.sand + k);
    // Paint covers a facet, as in shade_ground.
    const __m256i facet = _mm256_andnot_si256(
        has_paint, _mm256_and_si256(_mm256_and_si256(texel, _mm256_set1_epi32(1)), hit_ground));
    // Truncated to 16 bits as the scalar cast does, then packed without saturating.
    const __m256i sand = _mm256_and_si256(
        _mm256_srli_epi32(
            _mm256_mullo_epi32(_mm256_and_si256(texel, _mm256_set1_epi32(0xfe)), sand_scale), 8),
        _mm256_set1_epi32(0xffff));
    const __m256i ground =
        paint_bytes ? _mm256_blendv_epi8(sand, palette_avx2(s, paint_bytes), has_paint) : sand;
    const __m256i value = _mm256_and_si256(lane_valid, _mm256_blendv_epi8(sky, ground, hit_ground));
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi32(value, value), 0x08);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + k), _mm256_castsi256_si128(packed));
    // Facet lanes (a few in a thousand) add their glint over the sand, as shade_ground does.
    const int facet_bits = _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_slli_epi32(facet, 31)));
    for (int bits = facet_bits; bits; bits &= bits - 1) {
      const int j = k + std::countr_zero(static_cast<unsigned>(bits));
      glints += shade_mono_facet(s, g, j, dst + j);
    }
    if (labels) {
      const int valid_bits = _mm256_movemask_ps(_mm256_castsi256_ps(lane_valid));
      const int ground_bits = _mm256_movemask_ps(_mm256_castsi256_ps(hit_ground));
      const int paint_bits = _mm256_movemask_ps(_mm256_castsi256_ps(has_paint));
      for (int j = 0; j < 8; ++j) {
        labels[k + j] = !(valid_bits >> j & 1)   ? Label::outside_lens
                        : (paint_bits >> j & 1)  ? Label::marking
                        : (ground_bits >> j & 1) ? Label::ground
                                                 : Label::sky;
      }
    }
  }
  for (; k < m; ++k) {
    const Label label = shade_unobstructed<1>(s, g, valid, k, dst + k, glints);
    if (labels) labels[k] = label;
  }
  return glints;
}

// Colour radiance of each lane's paint index (one byte per lane), channel c.
__attribute__((target("avx2"))) __m256i palette_channel_avx2(const GroundShading& s,
                                                             std::uint64_t paint_bytes, int c) {
  alignas(32) std::int32_t radiance[8];
  for (int j = 0; j < 8; ++j) radiance[j] = s.palette[(paint_bytes >> (8 * j)) & 0xffu][c];
  return _mm256_load_si256(reinterpret_cast<const __m256i*>(radiance));
}

// The pshufb masks that interleave three vectors of eight 16-bit channels (red, green,
// blue) into 24 words r0 g0 b0 r1 ...: kInterleave[o][c] moves channel c's words into
// output vector o (words 8 o .. 8 o + 7), zeroing the others.
struct InterleaveMasks {
  alignas(16) std::uint8_t bytes[3][3][16];
};
constexpr InterleaveMasks make_interleave_masks() {
  InterleaveMasks m{};
  for (int o = 0; o < 3; ++o) {
    for (int c = 0; c < 3; ++c) {
      for (int word = 0; word < 8; ++word) {
        const int n = 8 * o + word, pixel = n / 3;
        const bool mine = n % 3 == c;
        m.bytes[o][c][2 * word] = mine ? static_cast<std::uint8_t>(2 * pixel) : 0x80;
        m.bytes[o][c][2 * word + 1] = mine ? static_cast<std::uint8_t>(2 * pixel + 1) : 0x80;
      }
    }
  }
  return m;
}
constexpr InterleaveMasks kInterleave = make_interleave_masks();

// A colour row no primitive can reach, eight lanes at a time with AVX2: outside the lens,
// sky, paint and sand per channel, interleaved into RGB words, then the glints of facet
// lanes one by one; a row's tail goes through shade_unobstructed. The bytes are those of
// the portable path (integer arithmetic, as shade_ground's). Returns the glint count.
template <bool kPaint>
__attribute__((target("avx2"), always_inline)) inline int shade_unobstructed_row_rgb_avx2(
    int m, const GroundShading& s, const GroundPassRow& g, const std::uint8_t* valid,
    std::uint16_t* dst, Label* labels) {
  const __m256i zero = _mm256_setzero_si256();
  const __m256 inf = _mm256_set1_ps(std::numeric_limits<float>::infinity());
  const __m256i sand_scale = _mm256_set1_epi32(static_cast<int>(s.sand_scale));
  const __m256i byte_mask = _mm256_set1_epi32(0xff), word_mask = _mm256_set1_epi32(0xffff);
  const __m256i sky[3] = {_mm256_set1_epi32(s.sky[0]), _mm256_set1_epi32(s.sky[1]),
                          _mm256_set1_epi32(s.sky[2])};
  int glints = 0;
  int k = 0;
  for (; k + 8 <= m; k += 8) {
    std::uint64_t valid_bytes;
    std::memcpy(&valid_bytes, valid + k, sizeof valid_bytes);
    const __m256i lane_valid = _mm256_cmpgt_epi32(
        _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(valid_bytes))), zero);
    const __m256i hit_ground = _mm256_and_si256(
        lane_valid, _mm256_castps_si256(_mm256_cmp_ps(_mm256_loadu_ps(g.t + k), inf, _CMP_LT_OQ)));
    const std::uint64_t paint_bytes = kPaint ? group_paint_avx2(s, g, k, hit_ground) : 0;
    const __m256i has_paint = _mm256_cmpgt_epi32(
        _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(static_cast<long long>(paint_bytes))), zero);
    // Scalar loads, as for mono (every index is within the texture).
    const int* index = g.sand + k;
    const std::uint32_t* rgb = s.sand_rgb;
    const __m256i texel =
        _mm256_setr_epi32(static_cast<int>(rgb[index[0]]), static_cast<int>(rgb[index[1]]),
                          static_cast<int>(rgb[index[2]]), static_cast<int>(rgb[index[3]]),
                          static_cast<int>(rgb[index[4]]), static_cast<int>(rgb[index[5]]),
                          static_cast<int>(rgb[index[6]]), static_cast<int>(rgb[index[7]]));
    // Paint covers a facet, as in shade_ground.
    const __m256i facet = _mm256_andnot_si256(
        has_paint,
        _mm256_and_si256(_mm256_cmpgt_epi32(_mm256_srli_epi32(texel, 24), zero), hit_ground));
    __m128i words[3];
    for (int c = 0; c < 3; ++c) {
      const __m256i channel = _mm256_and_si256(_mm256_srli_epi32(texel, 8 * c), byte_mask);
      // Truncated to 16 bits as the scalar cast does, then packed without saturating.
      const __m256i sand = _mm256_and_si256(
          _mm256_srli_epi32(_mm256_mullo_epi32(channel, sand_scale), 8), word_mask);
      const __m256i ground =
          paint_bytes ? _mm256_blendv_epi8(sand, palette_channel_avx2(s, paint_bytes, c), has_paint)
                      : sand;
      const __m256i value =
          _mm256_and_si256(lane_valid, _mm256_blendv_epi8(sky[c], ground, hit_ground));
      words[c] =
          _mm256_castsi256_si128(_mm256_permute4x64_epi64(_mm256_packus_epi32(value, value), 0x08));
    }
    for (int o = 0; o < 3; ++o) {
      auto mask = [&](int c) {
        return _mm_load_si128(reinterpret_cast<const __m128i*>(kInterleave.bytes[o][c]));
      };
      const __m128i out = _mm_or_si128(
          _mm_or_si128(_mm_shuffle_epi8(words[0], mask(0)), _mm_shuffle_epi8(words[1], mask(1))),
          _mm_shuffle_epi8(words[2], mask(2)));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 3 * k + 8 * o), out);
    }
    // Facet lanes add their glint over the sand, as shade_ground does.
    const int facet_bits = _mm256_movemask_ps(_mm256_castsi256_ps(facet));
    for (int bits = facet_bits; bits; bits &= bits - 1) {
      const int j = k + std::countr_zero(static_cast<unsigned>(bits));
      glints += shade_glint<3>(s.facet_normals[s.sand_rgb[g.sand[j]] >> 24], s.sun, g.dx[j],
                               g.dy[j], g.dz[j], s.cos_glint, s.glint_radiance, dst + 3 * j);
    }
    if (labels) {
      const int valid_bits = _mm256_movemask_ps(_mm256_castsi256_ps(lane_valid));
      const int ground_bits = _mm256_movemask_ps(_mm256_castsi256_ps(hit_ground));
      const int paint_bits = _mm256_movemask_ps(_mm256_castsi256_ps(has_paint));
      for (int j = 0; j < 8; ++j) {
        labels[k + j] = !(valid_bits >> j & 1)   ? Label::outside_lens
                        : (paint_bits >> j & 1)  ? Label::marking
                        : (ground_bits >> j & 1) ? Label::ground
                                                 : Label::sky;
      }
    }
  }
  for (; k < m; ++k) {
    const Label label = shade_unobstructed<3>(s, g, valid, k, dst + 3 * k, glints);
    if (labels) labels[k] = label;
  }
  return glints;
}

// The unobstructed row of kChannels (1: mono, 3: colour) with or without paint lookups.
template <int kChannels, bool kPaint>
__attribute__((target("avx2"), always_inline)) inline int shade_unobstructed_row_avx2(
    int m, const GroundShading& s, const GroundPassRow& g, const std::uint8_t* valid,
    std::uint16_t* dst, Label* labels) {
  if constexpr (kChannels == 1) {
    return shade_unobstructed_row_mono_avx2<kPaint>(m, s, g, valid, dst, labels);
  } else {
    return shade_unobstructed_row_rgb_avx2<kPaint>(m, s, g, valid, dst, labels);
  }
}

// shade_unobstructed_row_avx2 for a row whose lanes `open` says (primitives cover
// the others). Returns the glint count.
template <int kChannels>
__attribute__((target("avx2"))) int shade_open_row_avx2(bool paint, int m, const GroundShading& s,
                                                        const GroundPassRow& g,
                                                        const std::uint8_t* open,
                                                        std::uint16_t* dst, Label* labels) {
  return paint ? shade_unobstructed_row_avx2<kChannels, true>(m, s, g, open, dst, labels)
               : shade_unobstructed_row_avx2<kChannels, false>(m, s, g, open, dst, labels);
}

// Every row of a tile no primitive can reach, one call per tile: `dst` and `labels` (null:
// none) point at the tile's first pixel, rows `stride` pixels apart. Returns the glint count.
template <int kChannels, bool kPaint>
__attribute__((target("avx2"))) int shade_unobstructed_tile_avx2(
    int rows, int m, const GroundShading& s, const GroundPassTile& g, const std::uint8_t* valid,
    std::uint16_t* dst, Label* labels, std::size_t stride) {
  int glints = 0;
  for (int y = 0; y < rows; ++y) {
    glints += shade_unobstructed_row_avx2<kChannels, kPaint>(
        m, s, g.row(y), valid + y * Renderer::kTileWidth, dst + y * stride * kChannels,
        labels ? labels + y * stride : nullptr);
  }
  return glints;
}

// The planes through the camera and the four edges of a primitive's outline (a patch's
// rectangle, the square around a disk, a wall's rectangle), in the optical frame with unit
// normals pointing inwards: the rays that can hit the primitive lie inside all four. Much
// tighter than the bounding sphere for walls and for patches seen at a grazing angle.
struct OutlinePlanes {
  Eigen::Vector3f normal[4];
  bool valid = false;  // false: the camera is (nearly) in the outline's plane; use the sphere
};

OutlinePlanes outline_planes(const detail::RenderPrimitive& q, const Eigen::Matrix3d& Rt,
                             const Eigen::Vector3d& camera) {
  constexpr double kMinPlaneDistance = 1e-3;  // [m]; nearer, the outline's cone is flat
  Eigen::Vector3d middle, e1, e2;             // the outline's centre and half edges, field frame
  double camera_distance;                     // from the outline's plane [m]
  if (q.wall) {
    const double half_length = 0.5 * q.half_x, half_height = 0.5 * (double{q.z_top} - q.z);
    e1 = Eigen::Vector3d(q.c * half_length, q.s * half_length, 0.0);
    e2 = Eigen::Vector3d(0.0, 0.0, half_height);
    middle = Eigen::Vector3d(q.cx, q.cy, q.z) + e1 + e2;
    camera_distance = q.nx * (camera.x() - q.cx) + q.ny * (camera.y() - q.cy);
  } else {
    const double hx = q.half_x, hy = q.disk ? hx : double{q.half_y};  // a disk's half_y is r^2
    e1 = q.disk ? Eigen::Vector3d(hx, 0.0, 0.0) : Eigen::Vector3d(q.c * hx, q.s * hx, 0.0);
    e2 = q.disk ? Eigen::Vector3d(0.0, hy, 0.0) : Eigen::Vector3d(-q.s * hy, q.c * hy, 0.0);
    middle = Eigen::Vector3d(q.cx, q.cy, q.z);
    camera_distance = camera.z() - q.z;
  }
  OutlinePlanes out;
  if (std::abs(camera_distance) < kMinPlaneDistance) return out;
  Eigen::Vector3d corner[4];
  const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
  for (int i = 0; i < 4; ++i) corner[i] = Rt * (middle + sx[i] * e1 + sy[i] * e2 - camera);
  // Going round the corners, the inside is on the same side of every edge plane.
  const double orientation = corner[0].cross(corner[1]).dot(corner[2]) > 0.0 ? 1.0 : -1.0;
  for (int i = 0; i < 4; ++i) {
    out.normal[i] = (orientation * corner[i].cross(corner[(i + 1) % 4]).normalized()).cast<float>();
  }
  out.valid = true;
  return out;
}

// Whether a cone of rays (unit axis, half angle below 90 degrees) lies wholly outside one of
// the outline's planes, so that none of its rays can hit the primitive.
bool outside_outline(const OutlinePlanes& outline, const Eigen::Vector3f& axis, float sin_half) {
  if (!outline.valid) return false;
  for (const Eigen::Vector3f& n : outline.normal) {
    if (n.dot(axis) < -sin_half) return true;
  }
  return false;
}

// The primitives a tile's rays may hit, and the camera position, for the hit tests.
struct PrimitiveList {
  const detail::RenderPrimitive* primitives;
  const std::uint16_t* list;  // indices into primitives, unless all
  bool all;                   // test every primitive (the tile's list overflowed)
  int count;
  float ox, oy, oz;
  const LandingPattern* pattern;
  int index(int j) const { return all ? j : list[j]; }
};

// Nearest primitive hit by lane k's ray before the ground (-1: none) and whether the ray
// sees its back (wall) or black paint (pattern).
int nearest_hit(const PrimitiveList& p, const GroundPassRow& g, int k, bool& back) {
  float best = g.t[k];
  int hit = -1;
  back = false;
  for (int j = 0; j < p.count; ++j) {
    const int idx = p.index(j);
    const detail::RenderPrimitive& q = p.primitives[idx];
    if (!q.wall) {
      const float t = (q.z - p.oz) / g.dz[k];
      if (!(t > 0.f && t < best)) continue;
      const float px_m = p.ox + t * g.dx[k] - q.cx;
      const float py_m = p.oy + t * g.dy[k] - q.cy;
      const float u = q.c * px_m + q.s * py_m;
      const float v = -q.s * px_m + q.c * py_m;
      const bool inside = q.disk ? px_m * px_m + py_m * py_m <= q.half_y
                                 : std::abs(u) <= q.half_x && std::abs(v) <= q.half_y;
      if (inside) {
        best = t;
        hit = idx;
        back = q.pattern && p.pattern->is_black(u, v);
      }
    } else {
      const float denom = q.nx * g.dx[k] + q.ny * g.dy[k];
      if (std::abs(denom) < 1e-9f) continue;
      const float t = (q.nx * (q.cx - p.ox) + q.ny * (q.cy - p.oy)) / denom;
      if (!(t > 0.f && t < best)) continue;
      const float along = q.c * (p.ox + t * g.dx[k] - q.cx) + q.s * (p.oy + t * g.dy[k] - q.cy);
      const float z = p.oz + t * g.dz[k];
      if (along >= 0.f && along <= q.half_x && z >= q.z && z <= q.z_top) {
        best = t;
        hit = idx;
        back = denom > 0.f;  // the ray runs along the normal: it sees the back side
      }
    }
  }
  return hit;
}

// nearest_hit for lanes [k, k + 8) at once, with the same float operations in the same
// order, so each lane's answer is the scalar one. Patterns are looked up for the winner.
// Returns the lanes that hit a primitive as bits.
__attribute__((target("avx2"))) int nearest_hits_avx2(const PrimitiveList& p,
                                                      const GroundPassRow& g, int k, int* hit,
                                                      bool* back) {
  const __m256 dx = _mm256_loadu_ps(g.dx + k), dy = _mm256_loadu_ps(g.dy + k);
  const __m256 dz = _mm256_loadu_ps(g.dz + k);
  const __m256 zero = _mm256_setzero_ps();
  const __m256 sign = _mm256_set1_ps(-0.f);
  const __m256 ox = _mm256_set1_ps(p.ox), oy = _mm256_set1_ps(p.oy), oz = _mm256_set1_ps(p.oz);
  __m256 best = _mm256_loadu_ps(g.t + k);
  __m256i best_hit = _mm256_set1_epi32(-1);
  __m256 best_u = zero, best_v = zero;
  __m256 wall_back = zero;  // lanes whose current hit is a wall seen from behind
  for (int j = 0; j < p.count; ++j) {
    const int idx = p.index(j);
    const detail::RenderPrimitive& q = p.primitives[idx];
    __m256 hit_now, t;
    __m256 u = zero, v = zero, back_now = zero;
    if (!q.wall) {
      t = _mm256_div_ps(_mm256_set1_ps(q.z - p.oz), dz);
      const __m256 px_m =
          _mm256_sub_ps(_mm256_add_ps(ox, _mm256_mul_ps(t, dx)), _mm256_set1_ps(q.cx));
      const __m256 py_m =
          _mm256_sub_ps(_mm256_add_ps(oy, _mm256_mul_ps(t, dy)), _mm256_set1_ps(q.cy));
      u = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(q.c), px_m),
                        _mm256_mul_ps(_mm256_set1_ps(q.s), py_m));
      v = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(-q.s), px_m),
                        _mm256_mul_ps(_mm256_set1_ps(q.c), py_m));
      if (q.disk) {
        hit_now = _mm256_cmp_ps(_mm256_add_ps(_mm256_mul_ps(px_m, px_m), _mm256_mul_ps(py_m, py_m)),
                                _mm256_set1_ps(q.half_y), _CMP_LE_OQ);
      } else {
        hit_now = _mm256_and_ps(
            _mm256_cmp_ps(_mm256_andnot_ps(sign, u), _mm256_set1_ps(q.half_x), _CMP_LE_OQ),
            _mm256_cmp_ps(_mm256_andnot_ps(sign, v), _mm256_set1_ps(q.half_y), _CMP_LE_OQ));
      }
    } else {
      const __m256 denom = _mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(q.nx), dx),
                                         _mm256_mul_ps(_mm256_set1_ps(q.ny), dy));
      t = _mm256_div_ps(_mm256_set1_ps(q.nx * (q.cx - p.ox) + q.ny * (q.cy - p.oy)), denom);
      const __m256 along = _mm256_add_ps(
          _mm256_mul_ps(_mm256_set1_ps(q.c), _mm256_sub_ps(_mm256_add_ps(ox, _mm256_mul_ps(t, dx)),
                                                           _mm256_set1_ps(q.cx))),
          _mm256_mul_ps(_mm256_set1_ps(q.s), _mm256_sub_ps(_mm256_add_ps(oy, _mm256_mul_ps(t, dy)),
                                                           _mm256_set1_ps(q.cy))));
      const __m256 z = _mm256_add_ps(oz, _mm256_mul_ps(t, dz));
      hit_now = _mm256_and_ps(
          _mm256_and_ps(
              _mm256_cmp_ps(_mm256_andnot_ps(sign, denom), _mm256_set1_ps(1e-9f), _CMP_NLT_UQ),
              _mm256_and_ps(_mm256_cmp_ps(along, zero, _CMP_GE_OQ),
                            _mm256_cmp_ps(along, _mm256_set1_ps(q.half_x), _CMP_LE_OQ))),
          _mm256_and_ps(_mm256_cmp_ps(z, _mm256_set1_ps(q.z), _CMP_GE_OQ),
                        _mm256_cmp_ps(z, _mm256_set1_ps(q.z_top), _CMP_LE_OQ)));
      back_now = _mm256_cmp_ps(denom, zero, _CMP_GT_OQ);
    }
    hit_now = _mm256_and_ps(hit_now, _mm256_and_ps(_mm256_cmp_ps(t, zero, _CMP_GT_OQ),
                                                   _mm256_cmp_ps(t, best, _CMP_LT_OQ)));
    best = _mm256_blendv_ps(best, t, hit_now);
    best_hit = _mm256_castps_si256(_mm256_blendv_ps(
        _mm256_castsi256_ps(best_hit), _mm256_castsi256_ps(_mm256_set1_epi32(idx)), hit_now));
    best_u = _mm256_blendv_ps(best_u, u, hit_now);
    best_v = _mm256_blendv_ps(best_v, v, hit_now);
    wall_back = _mm256_blendv_ps(wall_back, back_now, hit_now);
  }
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(hit + k), best_hit);
  // back: the wall sides seen from behind as bytes (0 or 1), then the pattern hits' paint.
  const __m256i back32 = _mm256_and_si256(_mm256_castps_si256(wall_back), _mm256_set1_epi32(1));
  const __m128i back16 =
      _mm_packs_epi32(_mm256_castsi256_si128(back32), _mm256_extracti128_si256(back32, 1));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(back + k), _mm_packs_epi16(back16, back16));
  const int hit_bits =
      _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(best_hit, _mm256_set1_epi32(-1))));
  alignas(32) float us[8], vs[8];
  _mm256_store_ps(us, best_u);
  _mm256_store_ps(vs, best_v);
  for (int bits = hit_bits; bits; bits &= bits - 1) {
    const int j = std::countr_zero(static_cast<unsigned>(bits));
    if (p.primitives[hit[k + j]].pattern) back[k + j] = p.pattern->is_black(us[j], vs[j]);
  }
  return hit_bits;
}

// What the shadow pass needs: the frame's shadow casters, the sun's slope and the
// ground's shading in and out of the shadows.
struct ShadowPass {
  const detail::ShadowDisk* disks;
  float kx, ky;  // sun x / sun z, sun y / sun z: towards the sun, x and y per metre of height
  const GroundShading* lit;     // the tile's ground shading (what the row was shaded with)
  const GroundShading* shaded;  // the same under the sky alone, without glints
};

// Whether field point (x, y, z) is in the shadow of one of the casters in `mask`: its ray
// towards the sun meets the caster's height within the caster's disk.
bool in_shadow(const ShadowPass& sp, std::uint32_t mask, float x, float y, float z) {
  for (std::uint32_t bits = mask; bits; bits &= bits - 1) {
    const detail::ShadowDisk& d = sp.disks[std::countr_zero(bits)];
    const float rise = d.z - z;
    if (!(rise > 0.f)) continue;
    const float ex = x + rise * sp.kx - d.cx, ey = y + rise * sp.ky - d.cy;
    if (ex * ex + ey * ey <= d.r2) return true;
  }
  return false;
}

// Darkens the shaded row's pixels that lie in a shadow of the casters in `mask` to what the
// sky alone lights: a primitive takes its shadow radiance, the ground is shaded again
// without the sun (a glint there goes out, and leaves the count) and labelled shadow.
// Scalar and the same for every kernel, after the row is complete; returns the change of
// the glint count (zero or negative).
template <int kChannels>
__attribute__((noinline)) int shade_shadows(const ShadowPass& sp, std::uint32_t mask,
                                            const PrimitiveList& prims, const GroundPassRow& g,
                                            int m, const int* hits, const bool* backs,
                                            const std::uint8_t* valid, std::uint16_t* dst,
                                            Label* labels) {
  int glints = 0;
  for (int k = 0; k < m; ++k) {
    if (!valid[k]) continue;
    std::uint16_t* px = dst + k * kChannels;
    if (hits[k] >= 0) {
      const detail::RenderPrimitive& q = prims.primitives[hits[k]];
      const std::uint32_t q_mask = mask & q.shadow_bits;
      if (!q_mask) continue;
      float t;
      if (q.wall) {
        t = (q.nx * (q.cx - prims.ox) + q.ny * (q.cy - prims.oy)) /
            (q.nx * g.dx[k] + q.ny * g.dy[k]);
      } else {
        t = (q.z - prims.oz) / g.dz[k];
      }
      if (!in_shadow(sp, q_mask, prims.ox + t * g.dx[k], prims.oy + t * g.dy[k],
                     prims.oz + t * g.dz[k])) {
        continue;
      }
      const std::uint16_t* r = backs[k] ? q.shadow_radiance_back : q.shadow_radiance;
      for (int c = 0; c < kChannels; ++c) px[c] = r[c];
      continue;
    }
    const float t = g.t[k];
    if (!(t < std::numeric_limits<float>::infinity())) continue;  // sky
    if (!in_shadow(sp, mask, prims.ox + t * g.dx[k], prims.oy + t * g.dy[k], 0.f)) continue;
    const GroundShading& lit = *sp.lit;
    const bool facet = kChannels == 1 ? (lit.sand_mono[g.sand[k]] & 1u) != 0
                                      : (lit.sand_rgb[g.sand[k]] >> 24) != 0;
    if (facet) {  // the glint this pixel may have counted when it was lit
      std::uint16_t lit_px[kChannels];
      int counted = 0;
      shade_ground<kChannels>(lit, g, k, lit_px, counted);
      glints -= counted;
    }
    int none = 0;
    shade_ground<kChannels>(*sp.shaded, g, k, px, none);
    if (labels) labels[k] = Label::shadow;
  }
  return glints;
}

// A row that primitives may reach, with AVX2: each lane's nearest hit, the open lanes
// shaded as an unobstructed row (covered lanes count as outside the lens there), then the
// primitives painted over, then the shadows of the casters in `shadow_mask`. Adds the
// ray-primitive tests to `tests`; returns the glint count.
template <int kChannels>
__attribute__((target("avx2"))) int shade_row_with_primitives_avx2(
    bool paint, int m, const GroundShading& s, const PrimitiveList& prims, const GroundPassRow& g,
    const std::uint8_t* valid, std::uint16_t* dst, Label* labels, int& tests,
    const ShadowPass& shadows, std::uint32_t shadow_mask) {
  int hits[Renderer::kTileWidth];
  bool backs[Renderer::kTileWidth];
  std::uint32_t hit_bits = 0;  // bit k: lane k hits a primitive
  const int vector_lanes = m / 8 * 8;
  for (int k = 0; k < vector_lanes; k += 8) {
    hit_bits |= static_cast<std::uint32_t>(nearest_hits_avx2(prims, g, k, hits, backs)) << k;
  }
  for (int k = vector_lanes; k < m; ++k) {
    hits[k] = nearest_hit(prims, g, k, backs[k]);
    if (hits[k] >= 0) hit_bits |= 1u << k;
  }
  std::uint8_t open[Renderer::kTileWidth];
  int valid_lanes = 0;
  for (int k = 0; k < m; ++k) {
    open[k] = valid[k] & ~(hit_bits >> k) & 1u;
    valid_lanes += valid[k];
  }
  tests += prims.count * valid_lanes;
  const int glints = shade_open_row_avx2<kChannels>(paint, m, s, g, open, dst, labels);
  for (std::uint32_t bits = hit_bits; bits; bits &= bits - 1) {
    const int k = std::countr_zero(bits);
    if (!valid[k]) continue;
    const detail::RenderPrimitive& q = prims.primitives[hits[k]];
    const std::uint16_t* r = backs[k] ? q.radiance_back : q.radiance;
    for (int c = 0; c < kChannels; ++c) dst[k * kChannels + c] = r[c];
    if (labels) labels[k] = q.label;
  }
  if (shadow_mask) {
    return glints + shade_shadows<kChannels>(shadows, shadow_mask, prims, g, m, hits, backs, valid,
                                             dst, labels);
  }
  return glints;
}
}  // namespace

Renderer::Renderer(const CameraConfig& camera, const GroundAppearance& ground, Kernels kernels)
    : camera_(camera),
      ground_(ground),
      use_avx2_(kernels == Kernels::best && __builtin_cpu_supports("avx2")) {
  if (ground.sand.levels > kMaxSandLevels) {
    throw std::invalid_argument("Renderer: the sand texture has more mip levels than it handles");
  }
  build_ray_table();
  build_tiles();
}

std::size_t Renderer::ray_index(int x, int y) const {
  const int tx = x / kTileWidth, ty = y / kTileHeight;
  const std::size_t tile = static_cast<std::size_t>(ty) * tiles_x_ + tx;
  return tile * kTilePixels + static_cast<std::size_t>(y - ty * kTileHeight) * kTileWidth +
         (x - tx * kTileWidth);
}

void Renderer::build_ray_table() {
  const int w = width(), h = height();
  tiles_x_ = (w + kTileWidth - 1) / kTileWidth;
  tiles_y_ = (h + kTileHeight - 1) / kTileHeight;
  // Tile-major: a tile's rays are one contiguous block, so the per-frame pass
  // streams through memory (row-major, every tile row would start a new page).
  const std::size_t n = static_cast<std::size_t>(tiles_x_) * tiles_y_ * kTilePixels;
  ray_x_.assign(n, 0.f);
  ray_y_.assign(n, 0.f);
  ray_z_.assign(n, 0.f);
  valid_.assign(n, 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto ray = camera_.lens.unproject(Eigen::Vector2d(u, v));
      if (!ray) continue;
      const std::size_t i = ray_index(u, v);
      ray_x_[i] = static_cast<float>(ray->x());
      ray_y_[i] = static_cast<float>(ray->y());
      ray_z_[i] = static_cast<float>(ray->z());
      valid_[i] = 1;
    }
  }
}

void Renderer::TileCone::set(const Eigen::Vector3d& axis, double half_rad) {
  ax = static_cast<float>(axis.x());
  ay = static_cast<float>(axis.y());
  az = static_cast<float>(axis.z());
  cos_half = static_cast<float>(std::cos(half_rad));
  sin_half = static_cast<float>(std::sin(half_rad));
  half_angle_rad = static_cast<float>(half_rad);
  empty = false;
}

void Renderer::build_tiles() {
  const int w = width(), h = height();
  tiles_.assign(static_cast<std::size_t>(tiles_x_) * tiles_y_, TileCone{});
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      TileCone& cone = tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx];
      const int x0 = tx * kTileWidth, x1 = std::min(w, x0 + kTileWidth);
      const int y0 = ty * kTileHeight, y1 = std::min(h, y0 + kTileHeight);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const std::size_t i = ray_index(x, y);
          if (valid_[i]) sum += Eigen::Vector3d(ray_x_[i], ray_y_[i], ray_z_[i]);
        }
      }
      if (sum.norm() == 0.0) continue;
      const Eigen::Vector3d axis = sum.normalized();
      double max_angle = 0;
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const std::size_t i = ray_index(x, y);
          if (!valid_[i]) continue;
          const double c =
              std::clamp(axis.dot(Eigen::Vector3d(ray_x_[i], ray_y_[i], ray_z_[i])), -1.0, 1.0);
          max_angle = std::max(max_angle, std::acos(c));
        }
      }
      max_angle += kConeMarginRad;
      cone.set(axis, max_angle);
      // Angular pixel size at the tile centre, from the lens itself.
      const double uc = (x0 + x1) / 2.0, vc = (y0 + y1) / 2.0;
      const auto r0 = camera_.lens.unproject({uc, vc});
      const auto r1 = camera_.lens.unproject({uc + 1.0, vc});
      cone.pixel_angle_rad =
          (r0 && r1) ? static_cast<float>(std::acos(std::clamp(r0->dot(*r1), -1.0, 1.0)))
                     : static_cast<float>(max_angle / kTileWidth);
    }
  }
  tile_lists_.assign(tiles_.size() * kMaxPrimitivesPerTile, 0);
  tile_counts_.assign(tiles_.size(), 0);
  build_tile_groups();
}

void Renderer::build_tile_groups() {
  constexpr double kGroupMarginRad = 1e-4;  // over the float error of the tiles' tests
  groups_x_ = (tiles_x_ + kGroupTiles - 1) / kGroupTiles;
  groups_y_ = (tiles_y_ + kGroupTiles - 1) / kGroupTiles;
  tile_groups_.assign(static_cast<std::size_t>(groups_x_) * groups_y_, TileCone{});
  for (int gy = 0; gy < groups_y_; ++gy) {
    for (int gx = 0; gx < groups_x_; ++gx) {
      std::vector<const TileCone*> members;
      for (int ty = gy * kGroupTiles; ty < std::min(tiles_y_, (gy + 1) * kGroupTiles); ++ty) {
        for (int tx = gx * kGroupTiles; tx < std::min(tiles_x_, (gx + 1) * kGroupTiles); ++tx) {
          const TileCone& t = tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx];
          if (!t.empty) members.push_back(&t);
        }
      }
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (const TileCone* t : members) sum += Eigen::Vector3d(t->ax, t->ay, t->az);
      if (sum.norm() == 0.0) continue;
      // A cone around every member cone: the axis's angle to each plus its half angle.
      const Eigen::Vector3d axis = sum.normalized();
      double half = 0;
      for (const TileCone* t : members) {
        const double c =
            std::clamp(axis.dot(Eigen::Vector3d(t->ax, t->ay, t->az).normalized()), -1.0, 1.0);
        half = std::max(half, std::acos(c) + t->half_angle_rad);
      }
      half = std::min(half + kGroupMarginRad, std::numbers::pi);
      tile_groups_[static_cast<std::size_t>(gy) * groups_x_ + gx].set(axis, half);
    }
  }
}

// The bounding sphere and the outline planes of one primitive, seen from the camera in the
// optical frame: whether a cone of rays can reach the primitive.
struct PrimitiveReach {
  bool everywhere;  // the camera is inside the sphere
  Eigen::Vector3f dir;
  float sin_b, cos_b, half_b;  // the sphere's angular radius
  OutlinePlanes outline;

  template <typename Cone>
  bool reaches(const Cone& cone) const {
    if (!everywhere) {
      // Angle to the sphere's centre within the sum of the two half angles.
      const float cos_sum = cone.cos_half * cos_b - cone.sin_half * sin_b;
      const bool wraps = cone.half_angle_rad + half_b >= std::numbers::pi_v<float>;
      if (!wraps && cone.ax * dir.x() + cone.ay * dir.y() + cone.az * dir.z() < cos_sum) {
        return false;
      }
    }
    const bool narrow = cone.half_angle_rad < std::numbers::pi_v<float> / 2;
    return !(narrow && outside_outline(outline, {cone.ax, cone.ay, cone.az}, cone.sin_half));
  }
};

namespace {
// The reach of primitive q from the camera (field frame; Rt: optical <- world).
PrimitiveReach reach_of(const detail::RenderPrimitive& q, const Eigen::Matrix3f& Rt,
                        const Eigen::Matrix3d& Rt_d, const Eigen::Vector3f& camera) {
  const Eigen::Vector3f v = Rt * (Eigen::Vector3f(q.bound_x, q.bound_y, q.bound_z) - camera);
  const float dist = v.norm();
  PrimitiveReach p;
  p.everywhere = dist <= q.bound_radius * 1.001f + 1e-4f;
  p.sin_b = p.everywhere ? 1.f : q.bound_radius / dist;
  p.cos_b = std::sqrt(std::max(0.f, 1.f - p.sin_b * p.sin_b));
  p.half_b = std::asin(std::min(1.f, p.sin_b));
  p.dir = p.everywhere ? Eigen::Vector3f(0, 0, 1) : Eigen::Vector3f(v / dist);
  p.outline = outline_planes(q, Rt_d, camera.cast<double>());
  return p;
}
}  // namespace

template <typename Reach, typename F>
void Renderer::for_each_reached_tile(const Reach& reach, F&& f) const {
  // Groups of tiles first: most primitives reach few of them.
  for (int gy = 0; gy < groups_y_; ++gy) {
    for (int gx = 0; gx < groups_x_; ++gx) {
      const TileCone& group = tile_groups_[static_cast<std::size_t>(gy) * groups_x_ + gx];
      if (group.empty || !reach.reaches(group)) continue;
      const int ty1 = std::min(tiles_y_, (gy + 1) * kGroupTiles);
      const int tx1 = std::min(tiles_x_, (gx + 1) * kGroupTiles);
      for (int ty = gy * kGroupTiles; ty < ty1; ++ty) {
        for (int tx = gx * kGroupTiles; tx < tx1; ++tx) {
          const std::size_t t = static_cast<std::size_t>(ty) * tiles_x_ + tx;
          if (!tiles_[t].empty && reach.reaches(tiles_[t])) f(t);
        }
      }
    }
  }
}

void Renderer::cull_tiles(const Eigen::Matrix3f& R, const Eigen::Vector3f& camera,
                          std::size_t prim_count) {
  std::fill(tile_counts_.begin(), tile_counts_.end(), std::uint8_t{0});
  const Eigen::Matrix3f Rt = R.transpose();
  const Eigen::Matrix3d Rt_d = Rt.cast<double>();
  for (std::size_t k = 0; k < prim_count; ++k) {
    for_each_reached_tile(reach_of(primitives_[k], Rt, Rt_d, camera), [&](std::size_t t) {
      if (tile_counts_[t] == kAllPrimitives) return;
      if (tile_counts_[t] >= kMaxPrimitivesPerTile) {
        tile_counts_[t] = kAllPrimitives;
      } else {
        tile_lists_[t * kMaxPrimitivesPerTile + tile_counts_[t]++] = static_cast<std::uint16_t>(k);
      }
    });
  }
}

namespace {
constexpr float kMinShadowSunZ = 1e-3f;  // a lower sun casts no shadow the renderer draws
constexpr float kShadowSlack_m = 1e-3f;  // over the float error of the per-pixel test

// Whether the points (x, y, z) all lie well inside the shadow of disk d (the shadow volume
// is convex: the corners of a flat primitive decide for all of it).
bool wholly_in_shadow(const detail::ShadowDisk& d, float kx, float ky, const float (*points)[3],
                      int count, float extra_radius) {
  const float r = std::sqrt(d.r2) - extra_radius - kShadowSlack_m;
  if (!(r > 0.f)) return false;
  for (int i = 0; i < count; ++i) {
    const float rise = d.z - points[i][2];
    if (!(rise > kShadowSlack_m)) return false;
    const float ex = points[i][0] + rise * kx - d.cx, ey = points[i][1] + rise * ky - d.cy;
    if (ex * ex + ey * ey > r * r) return false;
  }
  return true;
}
}  // namespace

bool Renderer::prepare_shadows(const Scene& scene, const Eigen::Vector3f& sun) {
  shadows_.clear();
  if (scene.shadow_casters.empty() || !(sun.z() > kMinShadowSunZ)) return false;
  for (const ShadowCaster& c : scene.shadow_casters) {
    if (shadows_.size() == kMaxShadowCasters) break;
    if (!(c.radius_m > 0.0)) continue;
    const float r = static_cast<float>(c.radius_m);
    shadows_.push_back({static_cast<float>(c.centre_world_m.x()),
                        static_cast<float>(c.centre_world_m.y()),
                        static_cast<float>(c.centre_world_m.z()), r * r});
  }
  if (shadows_.empty()) return false;
  const float kx = sun.x() / sun.z(), ky = sun.y() / sun.z();
  // A sphere of radius R casts a shadow of half axes R and R / sun_z = R sqrt(1 + kx^2 + ky^2).
  const float stretch = std::sqrt(1.f + kx * kx + ky * ky);
  for (Primitive& q : primitives_) {
    float corners[4][3];
    int count = 4;
    float extra = 0.f;  // a disk: its radius around its centre
    if (q.wall) {
      const float bx = q.cx + q.half_x * q.c, by = q.cy + q.half_x * q.s;
      const float w[4][3] = {
          {q.cx, q.cy, q.z}, {q.cx, q.cy, q.z_top}, {bx, by, q.z}, {bx, by, q.z_top}};
      std::memcpy(corners, w, sizeof corners);
    } else if (q.disk) {
      corners[0][0] = q.cx;
      corners[0][1] = q.cy;
      corners[0][2] = q.z;
      count = 1;
      extra = q.half_x;
    } else {
      const float sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
      for (int i = 0; i < 4; ++i) {
        corners[i][0] = q.cx + sx[i] * q.half_x * q.c - sy[i] * q.half_y * q.s;
        corners[i][1] = q.cy + sx[i] * q.half_x * q.s + sy[i] * q.half_y * q.c;
        corners[i][2] = q.z;
      }
    }
    std::uint32_t bits = 0;
    bool whole = false;
    for (std::size_t i = 0; i < shadows_.size(); ++i) {
      const detail::ShadowDisk& d = shadows_[i];
      if (!(q.bound_z - q.bound_radius < d.z + kShadowSlack_m)) continue;  // above the caster
      const float rise = d.z - q.bound_z;
      const float ex = q.bound_x + rise * kx - d.cx, ey = q.bound_y + rise * ky - d.cy;
      const float reach = std::sqrt(d.r2) + q.bound_radius * stretch + kShadowSlack_m;
      if (ex * ex + ey * ey > reach * reach) continue;
      bits |= 1u << i;
      whole = whole || wholly_in_shadow(d, kx, ky, corners, count, extra);
    }
    if (whole) {  // no pixel of it needs the test
      std::copy(q.shadow_radiance, q.shadow_radiance + 3, q.radiance);
      std::copy(q.shadow_radiance_back, q.shadow_radiance_back + 3, q.radiance_back);
      bits = 0;
    }
    q.shadow_bits = bits;
  }
  return true;
}

void Renderer::cull_shadows(const Eigen::Matrix3f& R, const Eigen::Vector3f& camera,
                            const Eigen::Vector3f& sun, std::size_t prim_count) {
  tile_shadow_.assign(tiles_.size(), 0);
  const Eigen::Matrix3f Rt = R.transpose();
  const Eigen::Matrix3d Rt_d = Rt.cast<double>();
  const float kx = sun.x() / sun.z(), ky = sun.y() / sun.z();
  for (std::size_t i = 0; i < shadows_.size(); ++i) {
    const detail::ShadowDisk& d = shadows_[i];
    if (!(d.z > 0.f)) continue;  // no shadow on the ground
    // The shadow on the ground is the caster's disk moved along the sun: a disk primitive.
    Primitive g;
    g.disk = true;
    g.cx = d.cx - d.z * kx;
    g.cy = d.cy - d.z * ky;
    g.z = 0.f;
    g.half_x = std::sqrt(d.r2) + kShadowSlack_m;
    g.half_y = g.half_x * g.half_x;
    g.bound_x = g.cx;
    g.bound_y = g.cy;
    g.bound_z = 0.f;
    g.bound_radius = g.half_x;
    const std::uint32_t bit = 1u << i;
    for_each_reached_tile(reach_of(g, Rt, Rt_d, camera),
                          [&](std::size_t t) { tile_shadow_[t] |= bit; });
  }
  // Shadows on the primitives a tile lists.
  std::uint32_t any = 0;
  for (std::size_t k = 0; k < prim_count; ++k) any |= primitives_[k].shadow_bits;
  if (!any) return;
  for (std::size_t t = 0; t < tiles_.size(); ++t) {
    if (tile_counts_[t] == kAllPrimitives) {
      tile_shadow_[t] |= any;
      continue;
    }
    const std::uint16_t* list = &tile_lists_[t * kMaxPrimitivesPerTile];
    for (int j = 0; j < tile_counts_[t]; ++j) tile_shadow_[t] |= primitives_[list[j]].shadow_bits;
  }
}

Pose camera_pose(const CameraConfig& camera, const Pose& vehicle) {
  Pose out;
  out.p_world_m = vehicle.p_world_m + vehicle.q_world_body * camera.mount.p_body_camera_m;
  out.q_world_body = vehicle.q_world_body * Eigen::Quaterniond(camera.mount.R_body_camera);
  return out;
}

Pose Renderer::camera_pose(const Pose& vehicle) const {
  return rig::render::camera_pose(camera_, vehicle);
}

RenderStats Renderer::render(const Scene& scene, const Pose& vehicle_pose, RadianceImage& out,
                             std::vector<Label>* labels) {
  out.width = width();
  out.height = height();
  out.channels = channels();
  out.data.resize(static_cast<std::size_t>(width()) * height() * channels());
  const Output to{&out, nullptr, nullptr};
  return channels() == 3 ? render_impl<3>(scene, vehicle_pose, to, labels)
                         : render_impl<1>(scene, vehicle_pose, to, labels);
}

RenderStats Renderer::render(const Scene& scene, const Pose& vehicle_pose,
                             const FrameExposure& exposure, Image& out,
                             std::vector<Label>* labels) {
  if (out.width != width() || out.height != height() || exposure.channels() != channels() ||
      out.data.size() != static_cast<std::size_t>(width()) * height() * channels()) {
    throw std::invalid_argument("Renderer::render: the frame was begun for another camera size");
  }
  const Output to{nullptr, &exposure, &out};
  return channels() == 3 ? render_impl<3>(scene, vehicle_pose, to, labels)
                         : render_impl<1>(scene, vehicle_pose, to, labels);
}

template <int kChannels>
RenderStats Renderer::render_impl(const Scene& scene, const Pose& vehicle_pose, const Output& out,
                                  std::vector<Label>* labels) {
  const int w = width(), h = height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  if (labels) labels->resize(n);

  const Pose cam = camera_pose(vehicle_pose);
  const Eigen::Matrix3f R = cam.q_world_body.toRotationMatrix().cast<float>();  // world <- optical
  const float ox = static_cast<float>(cam.p_world_m.x());
  const float oy = static_cast<float>(cam.p_world_m.y());
  const float oz = static_cast<float>(cam.p_world_m.z());
  const Lighting& light = ground_.lighting;
  const Eigen::Vector3f sun = light.sun_direction_world.normalized().cast<float>();
  const float horizontal_light =
      static_cast<float>(light.ambient + light.sun * std::max(0.0f, sun.z()));
  const float sky_light = static_cast<float>(light.ambient);  // in a shadow: the sky alone

  auto radiance_of = [&](const Colour& albedo, float lighting, std::uint16_t* dst) {
    if constexpr (kChannels == 3) {
      for (int c = 0; c < 3; ++c) dst[c] = to_radiance(albedo[c] * lighting);
    } else {
      dst[0] = to_radiance(luminance(albedo) * lighting);
    }
  };

  // Flatten the scene's primitives for this frame.
  primitives_.clear();
  for (const auto& p : scene.patches) {
    Primitive q;
    q.disk = p.shape == HorizontalPatch::Shape::disk;
    q.pattern = p.material == HorizontalPatch::Material::landing_pattern && scene.pattern;
    q.cx = static_cast<float>(p.centre_world_m.x());
    q.cy = static_cast<float>(p.centre_world_m.y());
    q.z = static_cast<float>(p.centre_world_m.z());
    q.c = static_cast<float>(std::cos(p.yaw_rad));
    q.s = static_cast<float>(std::sin(p.yaw_rad));
    q.half_x = static_cast<float>(p.half_x_m);
    q.half_y = static_cast<float>(q.disk ? p.half_x_m * p.half_x_m : p.half_y_m);
    radiance_of(q.pattern ? scene.pattern->white : p.albedo, horizontal_light, q.radiance);
    if (q.pattern) radiance_of(scene.pattern->black, horizontal_light, q.radiance_back);
    radiance_of(q.pattern ? scene.pattern->white : p.albedo, sky_light, q.shadow_radiance);
    if (q.pattern) radiance_of(scene.pattern->black, sky_light, q.shadow_radiance_back);
    q.label = p.label;
    q.bound_x = q.cx;
    q.bound_y = q.cy;
    q.bound_z = q.z;
    q.bound_radius = static_cast<float>(q.disk ? p.half_x_m : std::hypot(p.half_x_m, p.half_y_m));
    primitives_.push_back(q);
  }
  for (const auto& wall : scene.walls) {
    const Eigen::Vector2d d = wall.b_world_m - wall.a_world_m;
    const double length = d.norm();
    if (length <= 0.0 || wall.z_top_m <= wall.z_bottom_m) continue;
    Primitive q;
    q.wall = true;
    q.cx = static_cast<float>(wall.a_world_m.x());
    q.cy = static_cast<float>(wall.a_world_m.y());
    q.z = static_cast<float>(wall.z_bottom_m);
    q.z_top = static_cast<float>(wall.z_top_m);
    q.c = static_cast<float>(d.x() / length);
    q.s = static_cast<float>(d.y() / length);
    q.half_x = static_cast<float>(length);
    q.nx = -q.s;
    q.ny = q.c;
    // Each side is lit by half the sky plus the sun when it faces it.
    const float sun_front = std::max(0.0f, q.nx * sun.x() + q.ny * sun.y());
    const float sun_back = std::max(0.0f, -(q.nx * sun.x() + q.ny * sun.y()));
    const float sky = static_cast<float>(light.ambient) * kVerticalSkyShare;
    radiance_of(wall.albedo, sky + static_cast<float>(light.sun) * sun_front, q.radiance);
    radiance_of(wall.albedo, sky + static_cast<float>(light.sun) * sun_back, q.radiance_back);
    radiance_of(wall.albedo, sky, q.shadow_radiance);
    radiance_of(wall.albedo, sky, q.shadow_radiance_back);
    q.label = wall.label;
    const Eigen::Vector2d mid = (wall.a_world_m + wall.b_world_m) / 2;
    q.bound_x = static_cast<float>(mid.x());
    q.bound_y = static_cast<float>(mid.y());
    q.bound_z = static_cast<float>((wall.z_bottom_m + wall.z_top_m) / 2);
    q.bound_radius =
        static_cast<float>(std::hypot(length / 2, (wall.z_top_m - wall.z_bottom_m) / 2));
    primitives_.push_back(q);
  }

  const std::size_t prim_count = std::min<std::size_t>(primitives_.size(), 65535);
  const bool shadows = prepare_shadows(scene, sun);
  cull_tiles(R, Eigen::Vector3f(ox, oy, oz), prim_count);
  if (shadows) cull_shadows(R, Eigen::Vector3f(ox, oy, oz), sun, prim_count);
  const Eigen::Matrix3d R_d = R.cast<double>();

  // Ground constants.
  const SandTexture& sand = ground_.sand;
  const MarkingMap& marks = ground_.marking_map;
  std::uint16_t palette_radiance[256][3] = {};
  for (std::size_t i = 1; i < marks.palette().size(); ++i) {
    radiance_of(marks.palette()[i], horizontal_light, palette_radiance[i]);
  }
  std::uint16_t sky_radiance[3];
  radiance_of(light.sky, 1.0f, sky_radiance);
  // Sand texel byte -> radiance, as a multiplier in 1/256 steps.
  const std::uint32_t sand_scale = static_cast<std::uint32_t>(
      std::lround(horizontal_light * RadianceImage::kRadianceOne * 256.0 / 255.0));
  const float cos_glint =
      static_cast<float>(std::cos(ground_.sand_model.glint_cone_deg * std::numbers::pi / 180.0));
  const float glint_rad = static_cast<float>(ground_.sand_model.glint_radiance);
  refresh_marking_slots(marks);
  GroundShading shading{};
  shading.sand_mono = sand.mono_blocked.data();
  shading.sand_rgb = sand.rgb_flat.data();
  shading.sand_scale = sand_scale;
  shading.mark_tiles = mark_tiles_.data();
  shading.mark_slot = mark_slot_.data();
  shading.painted_before = mark_painted_before_.data();
  shading.mark_texels = mark_texels_.data();
  shading.mark_tiles_x = static_cast<unsigned>(marks.tiles_x);
  shading.mark_tiles_y = static_cast<unsigned>(marks.tiles_y);
  shading.palette = palette_radiance;
  std::copy(sky_radiance, sky_radiance + 3, shading.sky);
  shading.facet_normals = sand.facet_normals.data();
  shading.sun = sun;
  shading.cos_glint = cos_glint;
  shading.glint_radiance = glint_rad;
  const bool vector_rows = use_avx2_;

  GroundPassInput in{};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) in.r[3 * r + c] = R(r, c);
  }
  in.ox = ox;
  in.oy = oy;
  in.oz = oz;
  in.max_range = static_cast<float>(light.max_ground_range_m);
  in.sand_inv_texel = sand.inv_texel;
  in.mark_inv_texel = marks.inv_texel;
  in.mark_origin_x = marks.origin_texels_x;
  in.mark_origin_y = marks.origin_texels_y;
  in.sand_mask = sand.size - 1;
  in.sand_bits = std::countr_zero(static_cast<unsigned>(sand.size));
  in.top_level = sand.levels - 1;
  for (int level = 0; level < kMaxSandLevels; ++level) {
    in.level_start[level] = sand_level_start(sand.size, std::min(level, in.top_level));
  }
  shading.level_start = in.level_start;
  shading.sand_levels = sand.levels;
  shading.sand_bits = in.sand_bits;
  const GroundPassFunction ground_pass_marks = ground_pass_for(kChannels, true, use_avx2_);
  const GroundPassFunction ground_pass_bare = ground_pass_for(kChannels, false, use_avx2_);
  GroundShading bare_shading = shading;  // the marking grid as if empty: no paint, no lookups
  bare_shading.mark_tiles_x = bare_shading.mark_tiles_y = 0;
  // The ground in a shadow: the sky's light alone, no glints.
  std::uint16_t shadow_palette[256][3] = {};
  if (shadows) {
    for (std::size_t i = 1; i < marks.palette().size(); ++i) {
      radiance_of(marks.palette()[i], sky_light, shadow_palette[i]);
    }
  }
  GroundShading shadow_shading = shading, bare_shadow_shading = bare_shading;
  for (GroundShading* dark : {&shadow_shading, &bare_shadow_shading}) {
    dark->palette = shadow_palette;
    dark->sand_scale = static_cast<std::uint32_t>(
        std::lround(sky_light * RadianceImage::kRadianceOne * 256.0 / 255.0));
    dark->glint_radiance = 0.f;
  }
  const float sun_kx = shadows ? sun.x() / sun.z() : 0.f;
  const float sun_ky = shadows ? sun.y() / sun.z() : 0.f;
  const ShadowPass lit_pass{shadows_.data(), sun_kx, sun_ky, &shading, &shadow_shading};
  const ShadowPass bare_pass{shadows_.data(), sun_kx, sun_ky, &bare_shading, &bare_shadow_shading};

  const std::uint8_t* const valid = valid_.data();

  RenderStats stats;
  GroundPassTile ground;
  // With the sensor fused in, a band of tile rows is shaded into a buffer that stays in
  // the L2 cache and exposed row by row once the band is complete.
  if (out.exposure) band_.resize(static_cast<std::size_t>(w) * kTileHeight * kChannels);
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      const std::size_t tile = static_cast<std::size_t>(ty) * tiles_x_ + tx;
      const TileCone& cone = tiles_[tile];
      const int x0 = tx * kTileWidth, x1 = std::min(w, x0 + kTileWidth);
      const int y0 = ty * kTileHeight, y1 = std::min(h, y0 + kTileHeight);
      const bool all = tile_counts_[tile] == kAllPrimitives;
      const int count = all ? static_cast<int>(prim_count) : tile_counts_[tile];
      const std::uint16_t* list = &tile_lists_[tile * kMaxPrimitivesPerTile];
      const PrimitiveList prims{primitives_.data(), list, all, count, ox, oy, oz, scene.pattern};
      in.footprint_scale = cone.pixel_angle_rad * sand.inv_texel;
      const std::size_t rays = tile * kTilePixels;
      // Tiles where no paint can show skip the marking texels and their lookups.
      const bool paint =
          !cone.empty &&
          may_show_paint(shading, in, R_d * Eigen::Vector3d(cone.ax, cone.ay, cone.az),
                         cone.sin_half);
      const GroundShading& tile_shading = paint ? shading : bare_shading;
      const std::uint32_t shadow_mask = shadows ? tile_shadow_[tile] : 0u;
      const ShadowPass& shadow_pass = paint ? lit_pass : bare_pass;
      if (!cone.empty) {
        (paint ? ground_pass_marks : ground_pass_bare)((y1 - y0) * kTileWidth, &ray_x_[rays],
                                                       &ray_y_[rays], &ray_z_[rays], in, ground);
      }
      if (vector_rows && count == 0 && shadow_mask == 0 && !cone.empty) {
        std::uint16_t* dst =
            out.radiance ? &out.radiance->data[(static_cast<std::size_t>(y0) * w + x0) * kChannels]
                         : &band_[static_cast<std::size_t>(x0) * kChannels];
        Label* tile_labels =
            labels ? labels->data() + static_cast<std::size_t>(y0) * w + x0 : nullptr;
        const std::uint8_t* tile_valid = valid + rays;
        stats.glint_pixels +=
            paint ? shade_unobstructed_tile_avx2<kChannels, true>(
                        y1 - y0, x1 - x0, tile_shading, ground, tile_valid, dst, tile_labels, w)
                  : shade_unobstructed_tile_avx2<kChannels, false>(
                        y1 - y0, x1 - x0, tile_shading, ground, tile_valid, dst, tile_labels, w);
        continue;
      }
      for (int y = y0; y < y1; ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * w;
        const int m = x1 - x0;
        std::uint16_t* dst = out.radiance
                                 ? &out.radiance->data[(row + x0) * kChannels]
                                 : &band_[(static_cast<std::size_t>(y - y0) * w + x0) * kChannels];
        if (cone.empty) {
          std::fill(dst, dst + m * kChannels, std::uint16_t{0});
          if (labels)
            std::fill(labels->begin() + row + x0, labels->begin() + row + x1, Label::outside_lens);
          continue;
        }
        const GroundPassRow g = ground.row(y - y0);
        const std::uint8_t* row_valid =
            valid + rays + static_cast<std::size_t>(y - y0) * kTileWidth;
        if (vector_rows) {
          stats.glint_pixels += shade_row_with_primitives_avx2<kChannels>(
              paint, m, tile_shading, prims, g, row_valid, dst,
              labels ? labels->data() + row + x0 : nullptr, stats.primitive_tests, shadow_pass,
              shadow_mask);
          continue;
        }
        int hits[kTileWidth];
        bool backs[kTileWidth];
        if (count == 0) {  // colour rows and the portable path: nothing to test
          std::fill(hits, hits + m, -1);
          std::fill(backs, backs + m, false);
        } else {
          const int vector_lanes = use_avx2_ ? m / 8 * 8 : 0;
          for (int k = 0; k < vector_lanes; k += 8) nearest_hits_avx2(prims, g, k, hits, backs);
          for (int k = vector_lanes; k < m; ++k) hits[k] = nearest_hit(prims, g, k, backs[k]);
        }
        for (int k = 0; k < m; ++k) {
          std::uint16_t* px = dst + k * kChannels;
          const std::size_t i = row + x0 + k;
          if (!row_valid[k]) {
            for (int c = 0; c < kChannels; ++c) px[c] = 0;
            if (labels) (*labels)[i] = Label::outside_lens;
            continue;
          }
          stats.primitive_tests += count;
          const int hit = hits[k];
          const bool back = backs[k];
          const float best = g.t[k];
          if (hit >= 0) {
            const Primitive& q = primitives_[hit];
            const std::uint16_t* r = back ? q.radiance_back : q.radiance;
            for (int c = 0; c < kChannels; ++c) px[c] = r[c];
            if (labels) (*labels)[i] = q.label;
            continue;
          }
          if (!(best < std::numeric_limits<float>::infinity())) {
            for (int c = 0; c < kChannels; ++c) px[c] = sky_radiance[c];
            if (labels) (*labels)[i] = Label::sky;
            continue;
          }
          const Label label = shade_ground<kChannels>(tile_shading, g, k, px, stats.glint_pixels);
          if (labels) (*labels)[i] = label;
        }
        if (shadow_mask) {
          stats.glint_pixels += shade_shadows<kChannels>(
              shadow_pass, shadow_mask, prims, g, m, hits, backs, row_valid, dst,
              labels ? labels->data() + row + x0 : nullptr);
        }
      }
    }
    if (out.exposure) expose_band(ty, *out.exposure, *out.image);
  }
  return stats;
}

void Renderer::refresh_marking_slots(const MarkingMap& marks) {
  const bool same = mark_tiles_.size() == marks.tiles.size() &&
                    std::equal(mark_tiles_.begin(), mark_tiles_.end(), marks.tiles.begin(),
                               [](const std::uint8_t* a, const auto& b) { return a == b.get(); });
  if (same) return;  // painted tiles are immutable: the same pointers hold the same paint
  constexpr std::size_t kTileTexels = std::size_t{1} << (2 * MarkingMap::kTileShift);
  const std::size_t row = static_cast<std::size_t>(marks.tiles_x) + 1;
  mark_painted_before_.assign(row * (marks.tiles_y + 1), 0);
  for (int y = 0; y < marks.tiles_y; ++y) {
    for (int x = 0; x < marks.tiles_x; ++x) {
      const bool painted = marks.tiles[static_cast<std::size_t>(y) * marks.tiles_x + x] != nullptr;
      mark_painted_before_[(y + 1) * row + x + 1] = mark_painted_before_[y * row + x + 1] +
                                                    mark_painted_before_[(y + 1) * row + x] -
                                                    mark_painted_before_[y * row + x] + painted;
    }
  }
  mark_tiles_.resize(marks.tiles.size());
  mark_slot_.assign(marks.tiles.size(), 0);
  mark_texels_.assign(kTileTexels, 0);  // slot 0: bare ground
  for (std::size_t i = 0; i < marks.tiles.size(); ++i) {
    mark_tiles_[i] = marks.tiles[i].get();
    if (!mark_tiles_[i]) continue;
    mark_slot_[i] = static_cast<std::int32_t>(mark_texels_.size() / kTileTexels);
    mark_texels_.insert(mark_texels_.end(), mark_tiles_[i], mark_tiles_[i] + kTileTexels);
  }
}

void Renderer::expose_band(int ty, const FrameExposure& exposure, Image& image) const {
  const std::size_t row_elements = static_cast<std::size_t>(width()) * channels();
  const int y0 = ty * kTileHeight, y1 = std::min(height(), y0 + kTileHeight);
  const TileCone* band_tiles = &tiles_[static_cast<std::size_t>(ty) * tiles_x_];
  for (int y = y0; y < y1; ++y) {
    const std::uint16_t* radiance = &band_[(y - y0) * row_elements];
    std::uint8_t* dst = &image.data[y * row_elements];
    // Runs of tiles outside the lens (zero radiance) take the sensor's table.
    for (int tx = 0; tx < tiles_x_;) {
      const bool dark = band_tiles[tx].empty;
      int end = tx + 1;
      while (end < tiles_x_ && band_tiles[end].empty == dark) ++end;
      const int x0 = tx * kTileWidth, x1 = std::min(width(), end * kTileWidth);
      const std::size_t e0 = static_cast<std::size_t>(x0) * channels();
      if (dark) {
        exposure.expose_dark_span(x0, y, x1 - x0, dst + e0);
      } else {
        exposure.expose_span(radiance + e0, x0, y, x1 - x0, dst + e0);
      }
      tx = end;
    }
  }
}

template RenderStats Renderer::render_impl<1>(const Scene&, const Pose&, const Output&,
                                              std::vector<Label>*);
template RenderStats Renderer::render_impl<3>(const Scene&, const Pose&, const Output&,
                                              std::vector<Label>*);

}  // namespace rig::render
