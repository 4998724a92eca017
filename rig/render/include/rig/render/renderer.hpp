#pragma once
// Per-pixel ray casting of a mostly planar scene.
//
// Each pixel's ray in the camera's optical frame is computed once from the lens
// model (the ray table). Per frame the table is rotated by the camera's attitude
// and every ray is intersected exactly with the ground plane z = 0 and with the
// few raised primitives of the Scene (planes at their own heights), nearest hit
// wins. Primitives are culled per 32 x 16 pixel tile with a cone that bounds the
// tile's rays, so a pixel only tests primitives that can be on it. Shadow casters
// (MAVs) darken what lies under them along the sun to its sky-lit radiance, in the
// tiles that may show their shadow only. See docs/rendering.md for why this is exact
// where geometry matters.

#include <cstdint>
#include <vector>

#include "rig/render/appearance.hpp"
#include "rig/render/camera_config.hpp"
#include "rig/render/scene.hpp"

namespace rig::render {

class FrameExposure;
struct Image;

namespace detail {
//! A scene primitive flattened for the renderer's inner loop, in the field frame (floats).
struct RenderPrimitive {
  bool wall = false;
  bool disk = false;
  bool pattern = false;
  float cx = 0, cy = 0, z = 0;   //!< patch centre and height; wall start point
  float c = 1, s = 0;            //!< patch yaw cosine/sine; wall direction
  float half_x = 0, half_y = 0;  //!< patch half sizes (disk: radius, radius^2); wall length
  float z_top = 0;               //!< wall top
  float nx = 0, ny = 0;          //!< wall normal
  std::uint16_t radiance[3] = {0, 0, 0};  //!< lit radiance (walls: per side below)
  std::uint16_t radiance_back[3] = {0, 0, 0};
  std::uint16_t shadow_radiance[3] = {0, 0, 0};  //!< radiance under the sky only (in a shadow)
  std::uint16_t shadow_radiance_back[3] = {0, 0, 0};
  std::uint32_t shadow_bits = 0;  //!< shadow casters whose shadow may fall on part of it
  Label label = Label::marker;
  float bound_x = 0, bound_y = 0, bound_z = 0, bound_radius = 0;  //!< bounding sphere
};

//! A shadow caster flattened for the renderer (field frame, floats).
struct ShadowDisk {
  float cx = 0, cy = 0, z = 0;  //!< centre [m]
  float r2 = 0;                 //!< radius squared [m^2]
};
}  // namespace detail

//! Scene radiance the lens forms on the sensor, per pixel and channel, as
//! fixed point: kRadianceOne is white paper lit by the full sun and sky.
struct RadianceImage {
  static constexpr int kRadianceOne = 4096;
  int width = 0, height = 0, channels = 1;
  std::vector<std::uint16_t> data;  //!< row-major, channels interleaved
};

//! Statistics of one rendered frame (recorded with the frame's truth).
struct RenderStats {
  int glint_pixels = 0;     //!< pixels showing a sun glint on the sand
  int primitive_tests = 0;  //!< ray-primitive tests done (culling efficiency)
};

//! Pose of `camera`'s optical frame in the field for a vehicle at `vehicle_pose` (no ray
//! table needed: what Renderer::camera_pose gives).
Pose camera_pose(const CameraConfig& camera, const Pose& vehicle_pose);

class Renderer {
 public:
  static constexpr int kTileWidth = 32;
  static constexpr int kTileHeight = 16;
  static constexpr int kTilePixels = kTileWidth * kTileHeight;

  //! Which inner loops to run: `best` takes the AVX2 ones where the CPU has AVX2;
  //! `portable` runs the plain C++ ones everywhere (tests compare the two byte for byte).
  enum class Kernels { best, portable };

  //! Builds the ray table and the tile cones for `camera`; `ground` must outlive the renderer.
  Renderer(const CameraConfig& camera, const GroundAppearance& ground,
           Kernels kernels = Kernels::best);

  //! Renders the scene seen by the camera mounted on a vehicle at `vehicle_pose`.
  //! `labels` (optional) receives a Label per pixel. No allocation once `out` has its size.
  RenderStats render(const Scene& scene, const Pose& vehicle_pose, RadianceImage& out,
                     std::vector<Label>* labels = nullptr);
  //! Renders and exposes in one pass: each band of tile rows goes through the sensor
  //! while its radiance is in the L2 cache, giving the bytes render() then
  //! SensorSimulator::expose() give. `exposure` and `out` come from SensorSimulator::begin_frame
  //! for this camera's size.
  RenderStats render(const Scene& scene, const Pose& vehicle_pose, const FrameExposure& exposure,
                     Image& out, std::vector<Label>* labels = nullptr);

  //! Pose of the camera's optical frame in the field for a vehicle pose.
  Pose camera_pose(const Pose& vehicle_pose) const;
  const CameraConfig& camera() const { return camera_; }
  int width() const { return camera_.lens.width_px; }
  int height() const { return camera_.lens.height_px; }
  int channels() const { return camera_.format == PixelFormat::rgb8 ? 3 : 1; }

 private:
  struct TileCone {
    float ax = 0, ay = 0, az = 1;  //!< axis of the cone (optical frame)
    float cos_half = 1, sin_half = 0, half_angle_rad = 0;
    float pixel_angle_rad = 0;  //!< angle between neighbouring pixels' rays
    bool empty = true;          //!< no pixel of the tile sees through the lens
    //! Makes this the (non-empty) cone about unit `axis` with half angle `half_rad`.
    void set(const Eigen::Vector3d& axis, double half_rad);
  };
  using Primitive = detail::RenderPrimitive;

  //! Where the shaded pixels go: a radiance image, or the sensor and an 8-bit image.
  struct Output {
    RadianceImage* radiance = nullptr;
    const FrameExposure* exposure = nullptr;
    Image* image = nullptr;
  };
  template <int kChannels>
  RenderStats render_impl(const Scene& scene, const Pose& vehicle_pose, const Output& out,
                          std::vector<Label>* labels);
  //! Copies the marking grid's painted tiles into mark_texels_ if they changed.
  void refresh_marking_slots(const MarkingMap& marks);
  //! Exposes the band of tile row `ty` from band_ into `image`.
  void expose_band(int ty, const FrameExposure& exposure, Image& image) const;
  //! Where pixel (x, y) sits in the tile-major ray table.
  std::size_t ray_index(int x, int y) const;
  void build_ray_table();
  void build_tiles();
  //! Cones around groups of kGroupTiles x kGroupTiles tiles, for culling in two steps.
  void build_tile_groups();
  //! Lists in tile_lists_ the primitives each tile's rays may reach (camera: field frame).
  void cull_tiles(const Eigen::Matrix3f& R_world_optical, const Eigen::Vector3f& camera,
                  std::size_t prim_count);
  //! Flattens the scene's shadow casters into shadows_ and marks the primitives they may
  //! fall on (those wholly in a shadow take their shadow radiance instead); false if no
  //! shadow can show (none, or the sun below the horizon).
  bool prepare_shadows(const Scene& scene, const Eigen::Vector3f& sun);
  //! Sets in tile_shadow_ the casters whose shadow a tile's rays may see: on the ground
  //! or on a primitive the tile lists (after cull_tiles).
  void cull_shadows(const Eigen::Matrix3f& R_world_optical, const Eigen::Vector3f& camera,
                    const Eigen::Vector3f& sun, std::size_t prim_count);
  //! Calls f(tile index) for every non-empty tile whose cone may reach `reach`.
  template <typename Reach, typename F>
  void for_each_reached_tile(const Reach& reach, F&& f) const;

  CameraConfig camera_;
  const GroundAppearance& ground_;
  bool use_avx2_ = false;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<float> ray_x_, ray_y_, ray_z_;  //!< unit rays in the optical frame, tile-major
  std::vector<std::uint8_t> valid_;           //!< 1 where a ray reaches the pixel, tile-major
  std::vector<TileCone> tiles_;
  static constexpr int kGroupTiles = 4;
  int groups_x_ = 0, groups_y_ = 0;
  std::vector<TileCone> tile_groups_;  //!< cones around groups of tiles
  // Per-frame scratch, kept to avoid allocation.
  std::vector<Primitive> primitives_;
  // The marking grid as the inner loops read it, rebuilt when its tiles change.
  std::vector<const std::uint8_t*> mark_tiles_;    //!< the grid's tiles (null: no paint)
  std::vector<std::int32_t> mark_slot_;            //!< per tile: its slot in mark_texels_, 0: none
  std::vector<std::uint8_t> mark_texels_;          //!< painted tiles in slots; slot 0 is bare
  std::vector<std::int32_t> mark_painted_before_;  //!< summed-area table of painted tiles
  std::vector<std::uint16_t> tile_lists_;
  std::vector<std::uint8_t> tile_counts_;
  std::vector<std::uint16_t> band_;          //!< one band of tile rows' radiance (fused sensor)
  std::vector<detail::ShadowDisk> shadows_;  //!< this frame's shadow casters
  std::vector<std::uint32_t> tile_shadow_;   //!< per tile: bit i, shadows_[i] may show there
};

}  // namespace rig::render
