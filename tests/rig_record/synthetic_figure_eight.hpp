#pragma once
// A synthetic run for the pictures: the MBZIRC arena (90 m x 60 m), a figure-eight
// track, a target vehicle driving it at 15 km/h, and a MAV that climbs, flies to
// the target, follows it and lands on it, with barometric drift and a LIDAR that
// only reads below 8 m. Seeded noise.
#include <cmath>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "rig/record/run_series.hpp"

namespace rig::record::testing {

// Point on the figure eight at arc parameter s in [0, 2 pi): a Gerono lemniscate
// stretched to the track's 95 m x 40 m extent.
inline std::pair<double, double> figure_eight(double s) {
  return {47.5 * std::sin(s), 20.0 * std::sin(2.0 * s)};
}

inline void write_synthetic_figure_eight(const std::filesystem::path& run_folder,
                                         double duration_s = 40.0) {
  RunSeriesWriter out(run_folder);
  out.shape("arena", {{-45, -30}, {45, -30}, {45, 30}, {-45, 30}}, true);
  std::vector<std::pair<double, double>> track;
  for (int i = 0; i < 400; ++i) track.push_back(figure_eight(2 * std::numbers::pi * i / 400));
  out.shape("track", track, true);
  std::mt19937_64 rng(17);
  std::normal_distribution<double> noise(0.0, 0.05);
  const double target_speed_m_s = 15.0 / 3.6;
  double s = 0.3, mx = 0.0, my = -25.0;
  out.mission_event(0.0, "mav1", "takeoff");
  out.mission_event(8.5, "mav1", "search");
  out.mission_event(20.4, "mav1", "approach");
  out.mission_event(32.0, "mav1", "land");
  const double dt = 0.02;
  for (int k = 0; k * dt <= duration_s; ++k) {
    const double t = k * dt;
    const auto [tx, ty] = figure_eight(s);
    const auto [nx, ny] = figure_eight(s + 1e-3);
    s += target_speed_m_s * dt / std::hypot(nx - tx, ny - ty) * 1e-3;
    out.pose(t, "target1", BodyKind::target, tx, ty, 1.7, std::atan2(ny - ty, nx - tx));
    // MAV: climb to 8 m, then move toward the target at up to 6 m/s, descend after 25 s.
    const double z =
        t < 8.5 ? 8.0 * t / 8.5 : (t < 25.0 ? 8.0 : std::max(1.7, 8.0 - (t - 25) * 0.9));
    if (t > 8.5) {
      const double dx = tx - mx, dy = ty - my, d = std::hypot(dx, dy);
      const double step = std::min(d, 6.0 * dt);
      if (d > 1e-9) mx += dx / d * step, my += dy / d * step;
    }
    out.pose(t, "mav1", BodyKind::mav, mx, my, z, 0.0);
    const double baro = z + 1.0 * t / duration_s + noise(rng);
    const double corrected = z + noise(rng) * 0.4;
    const double lidar = z < 8.0 - 1e-9 ? z + noise(rng) * 0.2 : std::nan("");
    out.heights(t, "mav1", z, baro, corrected, lidar);
  }
}

}  // namespace rig::record::testing
