#pragma once
// What the arena looks like, as data: the sand's procedural texture (seeded),
// the painted markings, the light, and the landing pattern. Loaded from
// models/render/arena_appearance.yaml and models/arenas/landing_pattern.yaml.
//
// Colours are albedos in [0, 1] per channel (red, green, blue); mono cameras
// see their mean (luminance weights 0.299, 0.587, 0.114).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

namespace rig::render {

//! An albedo per channel (red, green, blue) in [0, 1].
using Colour = Eigen::Vector3f;

//! Luminance of an albedo (what a mono sensor sees).
float luminance(const Colour& c);

//! A painted line segment, ring arc or filled rectangle on the ground.
struct Marking {
  enum class Kind { segment, arc, rectangle };
  Kind kind = Kind::segment;
  Eigen::Vector2d a_world_m{0, 0};    //!< segment start; arc centre; rectangle centre [m]
  Eigen::Vector2d b_world_m{0, 0};    //!< segment end; rectangle half sizes (x, y) [m]
  double radius_m = 0;                //!< arc radius [m]
  double start_rad = 0, end_rad = 0;  //!< arc angle range, counter-clockwise from +x [rad]
  double yaw_rad = 0;                 //!< rectangle rotation [rad]
  double width_m = 0.1;               //!< line width [m]
  Colour colour{1, 1, 1};
};

struct SandModel {
  double texel_m = 0.01;   //!< texel size [m]
  int tile_texels = 1024;  //!< the texture repeats every tile (power of two) [texels]
  Colour albedo{0.75, 0.62, 0.45};
  double grain_contrast = 0.15;   //!< relative amplitude of per-texel grain [1]
  double ripple_contrast = 0.12;  //!< relative amplitude of the large-scale ripples [1]
  double ripple_period_m = 0.6;   //!< wavelength of the ripples [m]
  double glint_fraction = 0.004;  //!< fraction of texels that are mirror-like facets [1]
  double glint_cone_deg = 3.0;    //!< half angle over which a facet reflects the sun [deg]
  double glint_tilt_deg = 12.0;   //!< facets' normals tilt up to this from vertical [deg]
  double glint_radiance = 4.0;    //!< a glint's radiance relative to white paper in sun [1]
  std::uint64_t seed = 1;         //!< texture seed
};

struct Lighting {
  Eigen::Vector3d sun_direction_world{0.3, 0.2, 0.93};  //!< unit vector towards the sun
  double ambient = 0.35;            //!< diffuse sky light on a horizontal surface, relative [1]
  double sun = 0.65;                //!< direct sun on a surface facing it, relative [1]
  Colour sky{0.85, 0.9, 1.0};       //!< radiance of the sky relative to white paper in sun [1]
  double max_ground_range_m = 400;  //!< beyond this the ground fades into haze (sky colour) [m]
};

//! The landing vehicle's platform and its crossed-circle pattern.
struct LandingPattern {
  double platform_size_x_m = 1.5;  //!< platform length along the vehicle [m]
  double platform_size_y_m = 1.5;  //!< platform width [m]
  double platform_height_m = 1.7;  //!< platform top above ground [m]
  double outer_diameter_m = 1.3;   //!< circle's outer diameter [m]
  double line_width_m = 0.05;      //!< width of the circle and the cross [m]
  double vehicle_length_m = 4.0;   //!< the vehicle body below the platform [m]
  double vehicle_width_m = 1.8;    //!< [m]
  Colour white{0.9, 0.9, 0.9};
  Colour black{0.05, 0.05, 0.05};
  Colour vehicle{0.3, 0.3, 0.32};

  //! True if platform-local (x, y) [m] lies on the black pattern.
  bool is_black(double x_m, double y_m) const;
};

//! Painted markings rasterised into a sparse grid of tiles (empty tiles cost nothing).
class MarkingMap {
 public:
  static constexpr int kTileShift = 6;  //!< 64 x 64 texels per tile
  MarkingMap() = default;
  MarkingMap(const std::vector<Marking>& markings, double texel_m);
  //! Palette index at world (x, y): 0 is bare ground.
  std::uint8_t index_at(float x_m, float y_m) const;
  const std::vector<Colour>& palette() const { return palette_; }
  double texel_m() const { return texel_m_; }
  //! Number of tiles holding paint (for the docs' memory figure).
  std::size_t painted_tiles() const;

  // Raw access for the renderer's inner loop.
  float inv_texel = 0;
  int origin_texels_x = 0, origin_texels_y = 0;  //!< texel index of the grid's corner
  int tiles_x = 0, tiles_y = 0;
  std::vector<std::shared_ptr<std::uint8_t[]>> tiles;  //!< shared: immutable once painted

 private:
  void paint(const Marking& m, std::uint8_t index);
  std::uint8_t* texel(int ix, int iy);
  std::vector<Colour> palette_;
  double texel_m_ = 0.02;
};

//! The sand texture: a periodic tile with mip levels. Each texel packs its albedo
//! with a facet id, so the renderer gets both with one load: 0 is diffuse sand,
//! other ids are mirror-like facets whose normals are in facet_normals (glints).
//! Mip levels average the albedo and keep one child's facet, so a pixel shows a
//! glint with the same probability at any distance.
struct SandTexture {
  static constexpr int kFacetNormals = 255;
  int size = 0;  //!< texels per side of level 0 (power of two)
  int levels = 0;
  float inv_texel = 0;  //!< 1 / texel size [1/m]
  //! Per level, mono: albedo in the upper seven bits (254 = 1.0), bit 0 set on a facet;
  //! one byte per texel keeps the hottest lookup's cache footprint small. A mono
  //! facet's id is mono_facet_id(index in mono_flat).
  std::vector<std::vector<std::uint8_t>> mono;
  //! Per level, colour: red | green << 8 | blue << 16 | facet << 24.
  std::vector<std::vector<std::uint32_t>> rgb;
  //! All levels in one array each (level L starts at 4 (size^2 - (size >> L)^2) / 3),
  //! so the renderer reaches any texel with one computed index and one load.
  std::vector<std::uint8_t> mono_flat;
  std::vector<std::uint32_t> rgb_flat;
  //! mono_flat with each level stored in 8 x 8 texel blocks of one 64-byte cache line
  //! (levels start where they do in mono_flat): the ground seen by a tile of pixels then
  //! touches a few cache lines instead of one per texel row. Index with blocked_offset.
  std::vector<std::uint8_t> mono_blocked;
  static constexpr int kBlockBits = 3;  //!< 8 x 8 texels per block; no level is smaller
  //! Unit normal of each facet id (index 0 unused).
  std::vector<Eigen::Vector3f> facet_normals;

  static SandTexture generate(const SandModel& model);
  //! Offset of texel (x, y) in mono_blocked from its level's start, for a level of
  //! 2^side_bits texels per side.
  static int blocked_offset(int x, int y, int side_bits) {
    return ((((y >> kBlockBits) << (side_bits - kBlockBits)) + (x >> kBlockBits))
            << (2 * kBlockBits)) +
           ((y & ((1 << kBlockBits) - 1)) << kBlockBits) + (x & ((1 << kBlockBits) - 1));
  }
  //! Facet id (1..kFacetNormals) of a mono facet texel, hashed from its flat index.
  static unsigned mono_facet_id(std::uint32_t flat_index) {
    return 1u + ((flat_index * 2654435761u) >> 8) % kFacetNormals;
  }
};

//! Everything about the arena's look, ready for the renderer.
struct GroundAppearance {
  SandModel sand_model;
  SandTexture sand;
  std::vector<Marking> markings;
  MarkingMap marking_map;
  Lighting lighting;
};

//! Loads models/render/arena_appearance.yaml (sand, lighting, markings); throws ParameterError.
GroundAppearance load_ground_appearance(const std::filesystem::path& path);
//! Builds the textures of an appearance whose models were filled in by code (tests).
void build_ground_appearance(GroundAppearance& appearance);
//! Loads models/arenas/landing_pattern.yaml; throws ParameterError.
LandingPattern load_landing_pattern(const std::filesystem::path& path);

}  // namespace rig::render
