#include "rig/render/renderer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

namespace rig::render {

namespace {
constexpr int kMaxPrimitivesPerTile = 24;  // beyond this a tile tests every primitive
constexpr std::uint8_t kAllPrimitives = 255;
constexpr float kConeMarginRad = 1e-3f;    // numerical slack on the tile cones
constexpr float kMinDownRay = 1e-6f;       // rays this close to horizontal never reach the ground
constexpr float kVerticalSkyShare = 0.5f;  // a wall sees half the sky a horizontal surface sees

std::uint16_t to_radiance(float relative) {
  const float v = relative * RadianceImage::kRadianceOne;
  return static_cast<std::uint16_t>(std::clamp(v + 0.5f, 0.0f, 65535.0f));
}

int floor_to_int(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}

// floor(log2(v)) for v >= 1 from the float's exponent; 0 below 1.
int floor_log2(float v) {
  if (!(v >= 1.0f)) return 0;
  return static_cast<int>((std::bit_cast<std::uint32_t>(v) >> 23) & 0xff) - 127;
}
}  // namespace

Renderer::Renderer(const CameraConfig& camera, const GroundAppearance& ground)
    : camera_(camera), ground_(ground) {
  build_ray_table();
  build_tiles();
}

void Renderer::build_ray_table() {
  const int w = width(), h = height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  ray_x_.assign(n, 0.f);
  ray_y_.assign(n, 0.f);
  ray_z_.assign(n, 0.f);
  valid_.assign(n, 0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const auto ray = camera_.lens.unproject(Eigen::Vector2d(u, v));
      if (!ray) continue;
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      ray_x_[i] = static_cast<float>(ray->x());
      ray_y_[i] = static_cast<float>(ray->y());
      ray_z_[i] = static_cast<float>(ray->z());
      valid_[i] = 1;
    }
  }
}

void Renderer::build_tiles() {
  const int w = width(), h = height();
  tiles_x_ = (w + kTileWidth - 1) / kTileWidth;
  tiles_y_ = (h + kTileHeight - 1) / kTileHeight;
  tiles_.assign(static_cast<std::size_t>(tiles_x_) * tiles_y_, TileCone{});
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      TileCone& cone = tiles_[static_cast<std::size_t>(ty) * tiles_x_ + tx];
      const int x0 = tx * kTileWidth, x1 = std::min(w, x0 + kTileWidth);
      const int y0 = ty * kTileHeight, y1 = std::min(h, y0 + kTileHeight);
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          if (valid_[i]) sum += Eigen::Vector3d(ray_x_[i], ray_y_[i], ray_z_[i]);
        }
      }
      if (sum.norm() == 0.0) continue;
      const Eigen::Vector3d axis = sum.normalized();
      double max_angle = 0;
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          if (!valid_[i]) continue;
          const double c =
              std::clamp(axis.dot(Eigen::Vector3d(ray_x_[i], ray_y_[i], ray_z_[i])), -1.0, 1.0);
          max_angle = std::max(max_angle, std::acos(c));
        }
      }
      max_angle += kConeMarginRad;
      cone.ax = static_cast<float>(axis.x());
      cone.ay = static_cast<float>(axis.y());
      cone.az = static_cast<float>(axis.z());
      cone.cos_half = static_cast<float>(std::cos(max_angle));
      cone.sin_half = static_cast<float>(std::sin(max_angle));
      cone.half_angle_rad = static_cast<float>(max_angle);
      // Angular pixel size at the tile centre, from the lens itself.
      const double uc = (x0 + x1) / 2.0, vc = (y0 + y1) / 2.0;
      const auto r0 = camera_.lens.unproject({uc, vc});
      const auto r1 = camera_.lens.unproject({uc + 1.0, vc});
      cone.pixel_angle_rad =
          (r0 && r1) ? static_cast<float>(std::acos(std::clamp(r0->dot(*r1), -1.0, 1.0)))
                     : static_cast<float>(max_angle / kTileWidth);
      cone.empty = false;
    }
  }
  tile_lists_.assign(tiles_.size() * kMaxPrimitivesPerTile, 0);
  tile_counts_.assign(tiles_.size(), 0);
}

Pose Renderer::camera_pose(const Pose& vehicle) const {
  Pose out;
  out.p_world_m = vehicle.p_world_m + vehicle.q_world_body * camera_.mount.p_body_m;
  out.q_world_body = vehicle.q_world_body * Eigen::Quaterniond(camera_.mount.R_body_camera);
  return out;
}

RenderStats Renderer::render(const Scene& scene, const Pose& vehicle_pose, RadianceImage& out,
                             std::vector<Label>* labels) {
  return channels() == 3 ? render_impl<3>(scene, vehicle_pose, out, labels)
                         : render_impl<1>(scene, vehicle_pose, out, labels);
}

template <int kChannels>
RenderStats Renderer::render_impl(const Scene& scene, const Pose& vehicle_pose, RadianceImage& out,
                                  std::vector<Label>* labels) {
  const int w = width(), h = height();
  const std::size_t n = static_cast<std::size_t>(w) * h;
  out.width = w;
  out.height = h;
  out.channels = kChannels;
  out.data.resize(n * kChannels);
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
    q.label = wall.label;
    const Eigen::Vector2d mid = (wall.a_world_m + wall.b_world_m) / 2;
    q.bound_x = static_cast<float>(mid.x());
    q.bound_y = static_cast<float>(mid.y());
    q.bound_z = static_cast<float>((wall.z_bottom_m + wall.z_top_m) / 2);
    q.bound_radius =
        static_cast<float>(std::hypot(length / 2, (wall.z_top_m - wall.z_bottom_m) / 2));
    primitives_.push_back(q);
  }

  // Cull: which primitives can each tile's rays reach?
  const std::size_t prim_count = std::min<std::size_t>(primitives_.size(), 65535);
  std::fill(tile_counts_.begin(), tile_counts_.end(), std::uint8_t{0});
  const Eigen::Matrix3f Rt = R.transpose();
  for (std::size_t k = 0; k < prim_count; ++k) {
    const Primitive& q = primitives_[k];
    const Eigen::Vector3f v = Rt * Eigen::Vector3f(q.bound_x - ox, q.bound_y - oy, q.bound_z - oz);
    const float dist = v.norm();
    const bool everywhere = dist <= q.bound_radius * 1.001f + 1e-4f;
    const float sin_b = everywhere ? 1.f : q.bound_radius / dist;
    const float cos_b = std::sqrt(std::max(0.f, 1.f - sin_b * sin_b));
    const float half_b = std::asin(std::min(1.f, sin_b));
    const Eigen::Vector3f dir = everywhere ? Eigen::Vector3f(0, 0, 1) : Eigen::Vector3f(v / dist);
    for (std::size_t t = 0; t < tiles_.size(); ++t) {
      const TileCone& cone = tiles_[t];
      if (cone.empty || tile_counts_[t] == kAllPrimitives) continue;
      bool hit = everywhere;
      if (!hit) {
        // Angle to the sphere's centre within the sum of the two half angles.
        const float cos_sum = cone.cos_half * cos_b - cone.sin_half * sin_b;
        const bool wraps = cone.half_angle_rad + half_b >= std::numbers::pi_v<float>;
        hit = wraps || cone.ax * dir.x() + cone.ay * dir.y() + cone.az * dir.z() >= cos_sum;
      }
      if (!hit) continue;
      if (tile_counts_[t] >= kMaxPrimitivesPerTile) {
        tile_counts_[t] = kAllPrimitives;
      } else {
        tile_lists_[t * kMaxPrimitivesPerTile + tile_counts_[t]++] = static_cast<std::uint16_t>(k);
      }
    }
  }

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
  const float max_range = static_cast<float>(light.max_ground_range_m);
  const float cos_glint =
      static_cast<float>(std::cos(ground_.sand_model.glint_cone_deg * std::numbers::pi / 180.0));
  const float glint_rad =
      static_cast<float>(ground_.sand_model.glint_radiance * RadianceImage::kRadianceOne);
  const int sand_mask0 = sand.size - 1;
  const int top_level = sand.levels - 1;
  const int tile_shift = MarkingMap::kTileShift;
  const int tile_mask = (1 << tile_shift) - 1;

  RenderStats stats;
  alignas(32) float gx[kTileWidth], gy[kTileWidth], gt[kTileWidth], dxs[kTileWidth],
      dys[kTileWidth], dzs[kTileWidth];

  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      const std::size_t tile = static_cast<std::size_t>(ty) * tiles_x_ + tx;
      const TileCone& cone = tiles_[tile];
      const int x0 = tx * kTileWidth, x1 = std::min(w, x0 + kTileWidth);
      const int y0 = ty * kTileHeight, y1 = std::min(h, y0 + kTileHeight);
      const int count =
          tile_counts_[tile] == kAllPrimitives ? static_cast<int>(prim_count) : tile_counts_[tile];
      const bool all = tile_counts_[tile] == kAllPrimitives;
      const std::uint16_t* list = &tile_lists_[tile * kMaxPrimitivesPerTile];
      const float pixel_angle = cone.pixel_angle_rad * sand.inv_texel;
      for (int y = y0; y < y1; ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * w;
        std::uint16_t* dst = &out.data[(row + x0) * kChannels];
        if (cone.empty) {
          std::fill(dst, dst + (x1 - x0) * kChannels, std::uint16_t{0});
          if (labels)
            std::fill(labels->begin() + row + x0, labels->begin() + row + x1, Label::outside_lens);
          continue;
        }
        // Pass 1 (vectorisable): world rays and their ground hits.
        const int m = x1 - x0;
        const float* rx = &ray_x_[row + x0];
        const float* ry = &ray_y_[row + x0];
        const float* rz = &ray_z_[row + x0];
        for (int k = 0; k < m; ++k) {
          const float dx = R(0, 0) * rx[k] + R(0, 1) * ry[k] + R(0, 2) * rz[k];
          const float dy = R(1, 0) * rx[k] + R(1, 1) * ry[k] + R(1, 2) * rz[k];
          const float dz = R(2, 0) * rx[k] + R(2, 1) * ry[k] + R(2, 2) * rz[k];
          const float t = dz < -kMinDownRay ? -oz / dz : std::numeric_limits<float>::infinity();
          dxs[k] = dx;
          dys[k] = dy;
          dzs[k] = dz;
          gt[k] = t;
          gx[k] = ox + t * dx;
          gy[k] = oy + t * dy;
        }
        // Pass 2: nearest hit and its shade.
        for (int k = 0; k < m; ++k) {
          std::uint16_t* px = dst + k * kChannels;
          const std::size_t i = row + x0 + k;
          if (!valid_[i]) {
            for (int c = 0; c < kChannels; ++c) px[c] = 0;
            if (labels) (*labels)[i] = Label::outside_lens;
            continue;
          }
          float best =
              (gt[k] <= max_range && oz > 0.f) ? gt[k] : std::numeric_limits<float>::infinity();
          int hit = -1;
          bool back = false;
          for (int j = 0; j < count; ++j) {
            const int idx = all ? j : list[j];
            const Primitive& q = primitives_[idx];
            ++stats.primitive_tests;
            if (!q.wall) {
              const float t = (q.z - oz) / dzs[k];
              if (!(t > 0.f && t < best)) continue;
              const float px_m = ox + t * dxs[k] - q.cx;
              const float py_m = oy + t * dys[k] - q.cy;
              bool inside;
              if (q.disk) {
                inside = px_m * px_m + py_m * py_m <= q.half_y;
              } else {
                const float u = q.c * px_m + q.s * py_m;
                const float v = -q.s * px_m + q.c * py_m;
                inside = std::abs(u) <= q.half_x && std::abs(v) <= q.half_y;
              }
              if (inside) {
                best = t;
                hit = idx;
                back = false;
                if (q.pattern) {
                  const float u = q.c * px_m + q.s * py_m;
                  const float v = -q.s * px_m + q.c * py_m;
                  back = scene.pattern->is_black(u, v);
                }
              }
            } else {
              const float denom = q.nx * dxs[k] + q.ny * dys[k];
              if (std::abs(denom) < 1e-9f) continue;
              const float t = (q.nx * (q.cx - ox) + q.ny * (q.cy - oy)) / denom;
              if (!(t > 0.f && t < best)) continue;
              const float along = q.c * (ox + t * dxs[k] - q.cx) + q.s * (oy + t * dys[k] - q.cy);
              const float z = oz + t * dzs[k];
              if (along >= 0.f && along <= q.half_x && z >= q.z && z <= q.z_top) {
                best = t;
                hit = idx;
                back = denom > 0.f;  // the ray runs along the normal: it sees the back side
              }
            }
          }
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
          // Ground: paint, else sand at the mip level matching the pixel's footprint.
          const float mx = gx[k] * marks.inv_texel;
          const float my = gy[k] * marks.inv_texel;
          const int mix = floor_to_int(mx) - marks.origin_texels_x;
          const int miy = floor_to_int(my) - marks.origin_texels_y;
          const int mtx = mix >> tile_shift, mty = miy >> tile_shift;
          std::uint8_t paint = 0;
          if (mix >= 0 && miy >= 0 && mtx < marks.tiles_x && mty < marks.tiles_y) {
            const auto& t = marks.tiles[static_cast<std::size_t>(mty) * marks.tiles_x + mtx];
            if (t) paint = t[((miy & tile_mask) << tile_shift) + (mix & tile_mask)];
          }
          if (paint) {
            for (int c = 0; c < kChannels; ++c) px[c] = palette_radiance[paint][c];
            if (labels) (*labels)[i] = Label::marking;
            continue;
          }
          const int sx = floor_to_int(gx[k] * sand.inv_texel);
          const int sy = floor_to_int(gy[k] * sand.inv_texel);
          const float footprint = best * pixel_angle / std::sqrt(-dzs[k]);
          const int level = std::min(floor_log2(footprint), top_level);
          const int lmask = sand_mask0 >> level;
          const std::size_t ti = static_cast<std::size_t>(((sy >> level) & lmask)) * (lmask + 1) +
                                 ((sx >> level) & lmask);
          if constexpr (kChannels == 3) {
            const std::uint8_t* a = &sand.rgb[level][ti * 3];
            for (int c = 0; c < 3; ++c)
              px[c] = static_cast<std::uint16_t>((a[c] * sand_scale) >> 8);
          } else {
            px[0] = static_cast<std::uint16_t>((sand.mono[level][ti] * sand_scale) >> 8);
          }
          if (labels) (*labels)[i] = Label::ground;
          // Glints: a facet mirrors the sun into the camera when its normal is near the
          // half vector between the sun and the direction back to the camera.
          const std::size_t fi =
              static_cast<std::size_t>(sy & sand_mask0) * sand.size + (sx & sand_mask0);
          if (sand.facet[fi]) {
            const float fnx = sand.facet_nx[fi] * (1.f / 127.f);
            const float fny = sand.facet_ny[fi] * (1.f / 127.f);
            const float fnz = std::sqrt(std::max(0.f, 1.f - fnx * fnx - fny * fny));
            float hx = sun.x() - dxs[k], hy = sun.y() - dys[k], hz = sun.z() - dzs[k];
            const float hn = std::sqrt(hx * hx + hy * hy + hz * hz);
            const float cos_h = (hx * fnx + hy * fny + hz * fnz) / hn;
            if (cos_h >= cos_glint) {
              const float strength = (cos_h - cos_glint) / (1.f - cos_glint);
              const std::uint16_t g =
                  to_radiance(strength * glint_rad / RadianceImage::kRadianceOne);
              bool brighter = false;
              for (int c = 0; c < kChannels; ++c) {
                brighter |= g > px[c];
                px[c] = std::max(px[c], g);
              }
              stats.glint_pixels += brighter;
            }
          }
        }
      }
    }
  }
  return stats;
}

template RenderStats Renderer::render_impl<1>(const Scene&, const Pose&, RadianceImage&,
                                              std::vector<Label>*);
template RenderStats Renderer::render_impl<3>(const Scene&, const Pose&, RadianceImage&,
                                              std::vector<Label>*);

}  // namespace rig::render
