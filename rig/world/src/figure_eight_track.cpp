#include "rig/world/figure_eight_track.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rig::world {

FigureEightTrack::FigureEightTrack(const FigureEightGeometry& geometry) : geometry_(geometry) {
  const double r = geometry_.circle_radius_m;
  if (!(r > 0.0) || !(geometry_.centre_distance_m > 2.0 * r)) {
    throw std::invalid_argument("figure eight: centre_distance_m " +
                                std::to_string(geometry_.centre_distance_m) +
                                " must exceed twice circle_radius_m " + std::to_string(r));
  }
  half_distance_m_ = 0.5 * geometry_.centre_distance_m;
  tangent_m_ = std::sqrt(half_distance_m_ * half_distance_m_ - r * r);
  beta_rad_ = std::acos(r / half_distance_m_);
  arc_m_ = r * (2.0 * std::numbers::pi - 2.0 * beta_rad_);
  length_m_ = 4.0 * tangent_m_ + 2.0 * arc_m_;
}

TrackPose FigureEightTrack::local_pose(double s) const {
  const double r = geometry_.circle_radius_m;
  const double c = half_distance_m_;
  const double l = tangent_m_;
  const double sb = std::sin(beta_rad_);
  const double cb = std::cos(beta_rad_);
  TrackPose p;
  if (s < 2.0 * l) {  // first straight, direction (sin b, -cos b), from the left tangent point
    const Eigen::Vector2d u(sb, -cb);
    p.p_world_m = -l * u + s * u;
    p.heading_rad = std::atan2(u.y(), u.x());
    return p;
  }
  s -= 2.0 * l;
  if (s < arc_m_) {  // right circle, counter-clockwise from angle beta - pi
    const double a = beta_rad_ - std::numbers::pi + s / r;
    p.p_world_m = Eigen::Vector2d(c + r * std::cos(a), r * std::sin(a));
    p.heading_rad = a + 0.5 * std::numbers::pi;
    p.curvature_1_m = 1.0 / r;
    return p;
  }
  s -= arc_m_;
  if (s < 2.0 * l) {  // second straight, direction (-sin b, -cos b)
    const Eigen::Vector2d u(-sb, -cb);
    p.p_world_m = -l * u + s * u;
    p.heading_rad = std::atan2(u.y(), u.x());
    return p;
  }
  s -= 2.0 * l;  // left circle, clockwise from angle -beta
  const double a = -beta_rad_ - s / r;
  p.p_world_m = Eigen::Vector2d(-c + r * std::cos(a), r * std::sin(a));
  p.heading_rad = a - 0.5 * std::numbers::pi;
  p.curvature_1_m = -1.0 / r;
  return p;
}

TrackPose FigureEightTrack::pose_at(double s_m) const {
  double s = std::fmod(s_m, length_m_);
  if (s < 0.0) s += length_m_;
  TrackPose p = local_pose(s);
  const double o = geometry_.orientation_rad;
  const Eigen::Matrix2d rot{{std::cos(o), -std::sin(o)}, {std::sin(o), std::cos(o)}};
  p.p_world_m = geometry_.centre_world_m + rot * p.p_world_m;
  p.heading_rad = std::remainder(p.heading_rad + o, 2.0 * std::numbers::pi);
  return p;
}

}  // namespace rig::world
