#include "rig/render/appearance.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <random>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::render {

using firmware_bridge::params::ParameterNode;

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr int kSmallestMipTexels = 8;
constexpr int kBlotchWaves = 6;  // low-frequency sinusoids making the sand's blotches

std::uint8_t to_byte(double albedo) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(albedo * 255.0), 0L, 255L));
}

Colour load_colour(const ParameterNode& node, const std::string& key) {
  const auto v = node.numbers(key, 3);
  for (std::size_t i = 0; i < 3; ++i) {
    if (v[i] < 0.0 || v[i] > 1.0) node.fail(key, "three albedos in [0, 1]");
  }
  return Colour(static_cast<float>(v[0]), static_cast<float>(v[1]), static_cast<float>(v[2]));
}

// One 2x2 box-filter step of packed texels: channels of 8 bits below `facet_shift`
// are averaged, the facet byte is taken from the top-left child.
template <typename Texel>
std::vector<Texel> downsample(const std::vector<Texel>& src, int size, int channels,
                              int facet_shift) {
  const int half = size / 2;
  std::vector<Texel> out(static_cast<std::size_t>(half) * half);
  for (int y = 0; y < half; ++y) {
    for (int x = 0; x < half; ++x) {
      auto at = [&](int xx, int yy) { return src[static_cast<std::size_t>(yy) * size + xx]; };
      const Texel t[4] = {at(2 * x, 2 * y), at(2 * x + 1, 2 * y), at(2 * x, 2 * y + 1),
                          at(2 * x + 1, 2 * y + 1)};
      Texel packed = static_cast<Texel>((t[0] >> facet_shift) << facet_shift);
      for (int c = 0; c < channels; ++c) {
        int sum = 0;
        for (const Texel v : t) sum += (v >> (8 * c)) & 0xff;
        packed = static_cast<Texel>(packed | (static_cast<Texel>((sum + 2) / 4) << (8 * c)));
      }
      out[static_cast<std::size_t>(y) * half + x] = packed;
    }
  }
  return out;
}
// 2x2 box filter of mono texels: albedo bits averaged, the facet bit of the top-left child.
std::vector<std::uint8_t> downsample_mono(const std::vector<std::uint8_t>& src, int size) {
  const int half = size / 2;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(half) * half);
  for (int y = 0; y < half; ++y) {
    for (int x = 0; x < half; ++x) {
      auto at = [&](int xx, int yy) { return src[static_cast<std::size_t>(yy) * size + xx]; };
      const int sum = (at(2 * x, 2 * y) & 0xFE) + (at(2 * x + 1, 2 * y) & 0xFE) +
                      (at(2 * x, 2 * y + 1) & 0xFE) + (at(2 * x + 1, 2 * y + 1) & 0xFE);
      out[static_cast<std::size_t>(y) * half + x] =
          static_cast<std::uint8_t>((((sum + 2) / 4) & 0xFE) | (at(2 * x, 2 * y) & 1));
    }
  }
  return out;
}
// The mono levels in 8 x 8 texel blocks, level after level (SandTexture::mono_blocked).
std::vector<std::uint8_t> block_levels(const std::vector<std::vector<std::uint8_t>>& levels,
                                       int size) {
  std::vector<std::uint8_t> out;
  for (const auto& level : levels) {
    const std::size_t start = out.size();
    out.resize(start + level.size());
    const int side_bits = std::countr_zero(static_cast<unsigned>(size));
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        out[start + SandTexture::blocked_offset(x, y, side_bits)] =
            level[static_cast<std::size_t>(y) * size + x];
      }
    }
    size /= 2;
  }
  return out;
}
}  // namespace

float luminance(const Colour& c) {
  return 0.299f * c.x() + 0.587f * c.y() + 0.114f * c.z();
}

bool LandingPattern::is_black(double x_m, double y_m) const {
  const double r_out = outer_diameter_m / 2.0;
  const double half_w = line_width_m / 2.0;
  const double r = std::hypot(x_m, y_m);
  if (r <= r_out && r >= r_out - line_width_m) return true;  // the circle
  if (r > r_out) return false;
  return std::abs(x_m) <= half_w || std::abs(y_m) <= half_w;  // the cross, inside the circle
}

// ---------------------------------------------------------------------------
// Markings

MarkingMap::MarkingMap(const std::vector<Marking>& markings, double texel_m) : texel_m_(texel_m) {
  inv_texel = static_cast<float>(1.0 / texel_m);
  palette_.push_back(Colour::Zero());  // index 0: bare ground
  if (markings.empty()) return;
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const auto& m : markings) {
    Eigen::Vector2d a = m.a_world_m, b = m.a_world_m;
    if (m.kind == Marking::Kind::segment) {
      a = m.a_world_m.cwiseMin(m.b_world_m);
      b = m.a_world_m.cwiseMax(m.b_world_m);
    } else {
      const double reach = m.kind == Marking::Kind::arc ? m.radius_m : m.b_world_m.norm();
      a = (m.a_world_m.array() - reach).matrix();
      b = (m.a_world_m.array() + reach).matrix();
    }
    lo = lo.cwiseMin((a.array() - m.width_m).matrix());
    hi = hi.cwiseMax((b.array() + m.width_m).matrix());
  }
  const int tile = 1 << kTileShift;
  origin_texels_x = static_cast<int>(std::floor(lo.x() / texel_m));
  origin_texels_y = static_cast<int>(std::floor(lo.y() / texel_m));
  tiles_x = static_cast<int>(std::ceil((hi.x() - lo.x()) / texel_m)) / tile + 2;
  tiles_y = static_cast<int>(std::ceil((hi.y() - lo.y()) / texel_m)) / tile + 2;
  tiles.resize(static_cast<std::size_t>(tiles_x) * tiles_y);
  for (const auto& m : markings) {
    auto found = std::find(palette_.begin() + 1, palette_.end(), m.colour);
    if (found == palette_.end()) {
      if (palette_.size() == 255) continue;  // palette full; documented limit
      palette_.push_back(m.colour);
      found = palette_.end() - 1;
    }
    paint(m, static_cast<std::uint8_t>(found - palette_.begin()));
  }
}

std::uint8_t* MarkingMap::texel(int ix, int iy) {
  const int tx = (ix - origin_texels_x) >> kTileShift;
  const int ty = (iy - origin_texels_y) >> kTileShift;
  if (tx < 0 || ty < 0 || tx >= tiles_x || ty >= tiles_y) return nullptr;
  auto& t = tiles[static_cast<std::size_t>(ty) * tiles_x + tx];
  if (!t) {
    t = std::shared_ptr<std::uint8_t[]>(new std::uint8_t[1u << (2 * kTileShift)]);
    std::fill_n(t.get(), 1u << (2 * kTileShift), std::uint8_t{0});
  }
  const int mask = (1 << kTileShift) - 1;
  return &t[(((iy - origin_texels_y) & mask) << kTileShift) + ((ix - origin_texels_x) & mask)];
}

void MarkingMap::paint(const Marking& m, std::uint8_t index) {
  const double half_w = m.width_m / 2.0;
  Eigen::Vector2d lo, hi;
  if (m.kind == Marking::Kind::segment) {
    lo = m.a_world_m.cwiseMin(m.b_world_m).array() - half_w;
    hi = m.a_world_m.cwiseMax(m.b_world_m).array() + half_w;
  } else {
    const double reach = m.kind == Marking::Kind::arc ? m.radius_m + half_w : m.b_world_m.norm();
    lo = m.a_world_m.array() - reach;
    hi = m.a_world_m.array() + reach;
  }
  const double c = std::cos(m.yaw_rad), s = std::sin(m.yaw_rad);
  const Eigen::Vector2d ab = m.b_world_m - m.a_world_m;
  const double ab2 = std::max(ab.squaredNorm(), 1e-12);
  for (int iy = static_cast<int>(std::floor(lo.y() / texel_m_));
       iy <= static_cast<int>(std::ceil(hi.y() / texel_m_)); ++iy) {
    for (int ix = static_cast<int>(std::floor(lo.x() / texel_m_));
         ix <= static_cast<int>(std::ceil(hi.x() / texel_m_)); ++ix) {
      // Texel centres: a texel is painted when its centre is on the marking.
      const Eigen::Vector2d p((ix + 0.5) * texel_m_, (iy + 0.5) * texel_m_);
      bool on = false;
      if (m.kind == Marking::Kind::segment) {
        const double t = std::clamp((p - m.a_world_m).dot(ab) / ab2, 0.0, 1.0);
        on = (p - (m.a_world_m + t * ab)).norm() <= half_w;
      } else if (m.kind == Marking::Kind::arc) {
        const Eigen::Vector2d d = p - m.a_world_m;
        double angle = std::atan2(d.y(), d.x()) - m.start_rad;
        angle -= 2 * kPi * std::floor(angle / (2 * kPi));
        on = std::abs(d.norm() - m.radius_m) <= half_w && angle <= m.end_rad - m.start_rad;
      } else {
        const Eigen::Vector2d d = p - m.a_world_m;
        on = std::abs(c * d.x() + s * d.y()) <= m.b_world_m.x() &&
             std::abs(-s * d.x() + c * d.y()) <= m.b_world_m.y();
      }
      if (on) {
        if (std::uint8_t* t = texel(ix, iy)) *t = index;
      }
    }
  }
}

std::uint8_t MarkingMap::index_at(float x_m, float y_m) const {
  const int ix = static_cast<int>(std::floor(x_m * inv_texel)) - origin_texels_x;
  const int iy = static_cast<int>(std::floor(y_m * inv_texel)) - origin_texels_y;
  const int tx = ix >> kTileShift, ty = iy >> kTileShift;
  if (ix < 0 || iy < 0 || tx >= tiles_x || ty >= tiles_y) return 0;
  const auto& t = tiles[static_cast<std::size_t>(ty) * tiles_x + tx];
  if (!t) return 0;
  const int mask = (1 << kTileShift) - 1;
  return t[((iy & mask) << kTileShift) + (ix & mask)];
}

std::size_t MarkingMap::painted_tiles() const {
  return static_cast<std::size_t>(
      std::count_if(tiles.begin(), tiles.end(), [](const auto& t) { return t != nullptr; }));
}

// ---------------------------------------------------------------------------
// Sand

SandTexture SandTexture::generate(const SandModel& model) {
  SandTexture tex;
  tex.size = model.tile_texels;
  tex.inv_texel = static_cast<float>(1.0 / model.texel_m);
  const int n = tex.size;
  const double tile_m = n * model.texel_m;
  std::mt19937_64 rng(model.seed);
  // Facets draw from their own stream so the albedo does not depend on the glint settings.
  std::mt19937_64 facet_rng(model.seed ^ 0x9e3779b97f4a7c15ULL);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);

  // Periodic low-frequency field: sinusoids with whole cycles per tile, so the tile wraps.
  struct Wave {
    double kx, ky, phase, amplitude;
  };
  std::vector<Wave> waves;
  const double ripple_cycles = std::max(1.0, std::round(tile_m / model.ripple_period_m));
  const double ripple_dir = uniform(rng) * kPi;
  waves.push_back({std::round(ripple_cycles * std::cos(ripple_dir)),
                   std::round(ripple_cycles * std::sin(ripple_dir)), uniform(rng) * 2 * kPi,
                   model.ripple_contrast});
  for (int i = 0; i < kBlotchWaves; ++i) {
    waves.push_back({std::round(uniform(rng) * 6 - 3), std::round(uniform(rng) * 6 - 3),
                     uniform(rng) * 2 * kPi, model.ripple_contrast * 0.5 * uniform(rng)});
  }
  std::vector<std::uint32_t> rgb(static_cast<std::size_t>(n) * n);
  std::vector<std::uint8_t> mono(static_cast<std::size_t>(n) * n);
  const double max_tilt = model.glint_tilt_deg * kDeg;
  tex.facet_normals.assign(kFacetNormals + 1, Eigen::Vector3f(0, 0, 1));
  for (int f = 1; f <= kFacetNormals; ++f) {
    const double tilt = max_tilt * std::sqrt(uniform(facet_rng));
    const double azimuth = uniform(facet_rng) * 2 * kPi;
    tex.facet_normals[f] = Eigen::Vector3f(static_cast<float>(std::sin(tilt) * std::cos(azimuth)),
                                           static_cast<float>(std::sin(tilt) * std::sin(azimuth)),
                                           static_cast<float>(std::cos(tilt)));
  }
  std::uniform_int_distribution<int> facet_id(1, kFacetNormals);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      double low = 0;
      for (const auto& w : waves) {
        low += w.amplitude * std::sin(2 * kPi * (w.kx * x + w.ky * y) / n + w.phase);
      }
      const double grain = model.grain_contrast * normal(rng);
      const double factor = std::max(0.0, 1.0 + low + grain);
      const std::size_t i = static_cast<std::size_t>(y) * n + x;
      Colour c = model.albedo * static_cast<float>(factor);
      // A little hue variation between grains.
      for (int ch = 0; ch < 3; ++ch) c[ch] *= static_cast<float>(1.0 + 0.03 * normal(rng));
      const std::uint32_t facet =
          uniform(facet_rng) < model.glint_fraction ? facet_id(facet_rng) : 0;
      rgb[i] = to_byte(c[0]) | (std::uint32_t{to_byte(c[1])} << 8) |
               (std::uint32_t{to_byte(c[2])} << 16) | (facet << 24);
      mono[i] = static_cast<std::uint8_t>((to_byte(luminance(c)) & 0xFEu) | (facet ? 1u : 0u));
    }
  }
  tex.mono.push_back(std::move(mono));
  tex.rgb.push_back(std::move(rgb));
  for (int size = n; size > kSmallestMipTexels; size /= 2) {
    tex.mono.push_back(downsample_mono(tex.mono.back(), size));
    tex.rgb.push_back(downsample(tex.rgb.back(), size, 3, 24));
  }
  tex.levels = static_cast<int>(tex.mono.size());
  for (int level = 0; level < tex.levels; ++level) {
    tex.mono_flat.insert(tex.mono_flat.end(), tex.mono[level].begin(), tex.mono[level].end());
    tex.rgb_flat.insert(tex.rgb_flat.end(), tex.rgb[level].begin(), tex.rgb[level].end());
  }
  tex.mono_blocked = block_levels(tex.mono, n);
  return tex;
}

// ---------------------------------------------------------------------------
// Loading

void build_ground_appearance(GroundAppearance& a) {
  a.sand = SandTexture::generate(a.sand_model);
  a.marking_map = MarkingMap(a.markings, a.marking_map.texel_m());
}

namespace {
Marking load_marking(const ParameterNode& m) {
  Marking out;
  const std::string kind = m.choice("kind", {"segment", "arc", "rectangle"});
  out.width_m = m.number("width_m", 0.0, 100.0);
  out.colour = load_colour(m, "colour");
  if (kind == "segment") {
    out.kind = Marking::Kind::segment;
    const auto a = m.numbers("from_m", 2), b = m.numbers("to_m", 2);
    out.a_world_m = {a[0], a[1]};
    out.b_world_m = {b[0], b[1]};
  } else if (kind == "arc") {
    out.kind = Marking::Kind::arc;
    const auto c = m.numbers("centre_m", 2);
    out.a_world_m = {c[0], c[1]};
    out.radius_m = m.number("radius_m", 0.0, 1000.0);
    out.start_rad = m.number("start_deg", -360, 360) * kDeg;
    out.end_rad = m.number("end_deg", -360, 720) * kDeg;
    if (out.end_rad < out.start_rad) m.fail("end_deg", "an angle not below start_deg");
  } else {
    out.kind = Marking::Kind::rectangle;
    const auto c = m.numbers("centre_m", 2), s = m.numbers("size_m", 2);
    out.a_world_m = {c[0], c[1]};
    out.b_world_m = {s[0] / 2, s[1] / 2};
    out.yaw_rad = m.number("yaw_deg", -360, 360) * kDeg;
  }
  return out;
}
}  // namespace

GroundAppearance load_ground_appearance(const std::filesystem::path& path) {
  const ParameterNode root = ParameterNode::load_file(path);
  GroundAppearance a;
  const ParameterNode sand = root.child("sand");
  auto& s = a.sand_model;
  s.texel_m = sand.number("texel_m", 0.001, 1.0);
  s.tile_texels = static_cast<int>(sand.integer("tile_texels", 64, 4096));
  if ((s.tile_texels & (s.tile_texels - 1)) != 0) sand.fail("tile_texels", "a power of two");
  s.albedo = load_colour(sand, "albedo");
  s.grain_contrast = sand.number("grain_contrast", 0.0, 1.0);
  s.ripple_contrast = sand.number("ripple_contrast", 0.0, 1.0);
  s.ripple_period_m = sand.number("ripple_period_m", 0.01, 100.0);
  s.glint_fraction = sand.number("glint_fraction", 0.0, 0.5);
  s.glint_cone_deg = sand.number("glint_cone_deg", 0.01, 45.0);
  s.glint_tilt_deg = sand.number("glint_tilt_deg", 0.0, 60.0);
  s.glint_radiance = sand.number("glint_radiance", 0.0, 100.0);
  s.seed = static_cast<std::uint64_t>(sand.integer("seed", 0, 1LL << 52));

  const ParameterNode light = root.child("lighting");
  const double az = light.number("sun_azimuth_deg", -360, 360) * kDeg;
  const double el = light.number("sun_elevation_deg", 1, 90) * kDeg;
  a.lighting.sun_direction_world = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                    std::sin(el)};
  a.lighting.ambient = light.number("ambient", 0.0, 2.0);
  a.lighting.sun = light.number("sun", 0.0, 2.0);
  a.lighting.sky = load_colour(light, "sky");
  a.lighting.max_ground_range_m = light.number("max_ground_range_m", 1.0, 1e5);

  const ParameterNode marks = root.child("markings");
  const double marking_texel = marks.number("texel_m", 0.001, 1.0);
  const ParameterNode list = marks.child("items");
  for (std::size_t i = 0; i < list.size(); ++i) a.markings.push_back(load_marking(list.element(i)));
  a.marking_map = MarkingMap({}, marking_texel);
  build_ground_appearance(a);
  return a;
}

LandingPattern load_landing_pattern(const std::filesystem::path& path) {
  const ParameterNode root = ParameterNode::load_file(path);
  LandingPattern p;
  const ParameterNode platform = root.child("platform");
  p.platform_size_x_m = platform.number("size_x_m", 0.1, 10.0);
  p.platform_size_y_m = platform.number("size_y_m", 0.1, 10.0);
  p.platform_height_m = platform.number("height_m", 0.0, 10.0);
  const ParameterNode pattern = root.child("pattern");
  p.outer_diameter_m = pattern.number("outer_diameter_m", 0.01, 10.0);
  p.line_width_m = pattern.number("line_width_m", 0.001, 1.0);
  if (p.outer_diameter_m > std::min(p.platform_size_x_m, p.platform_size_y_m)) {
    pattern.fail("outer_diameter_m", "a circle that fits on the platform");
  }
  p.white = load_colour(pattern, "white");
  p.black = load_colour(pattern, "black");
  const ParameterNode vehicle = root.child("vehicle");
  p.vehicle_length_m = vehicle.number("length_m", 0.1, 20.0);
  p.vehicle_width_m = vehicle.number("width_m", 0.1, 10.0);
  p.vehicle = load_colour(vehicle, "colour");
  return p;
}

}  // namespace rig::render
