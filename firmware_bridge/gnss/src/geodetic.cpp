#include "firmware_bridge/gnss/geodetic.hpp"

#include <cmath>
#include <numbers>

namespace firmware_bridge::gnss {

namespace {
constexpr double kA = 6378137.0;            // WGS84 semi-major axis [m]
constexpr double kF = 1.0 / 298.257223563;  // WGS84 flattening
constexpr double kE2 = kF * (2.0 - kF);     // first eccentricity squared
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

Ecef ecef_from_geodetic(const Geodetic& g) {
  const double lat = g.latitude_deg * kDeg;
  const double lon = g.longitude_deg * kDeg;
  const double n = kA / std::sqrt(1.0 - kE2 * std::sin(lat) * std::sin(lat));
  return {(n + g.height_m) * std::cos(lat) * std::cos(lon),
          (n + g.height_m) * std::cos(lat) * std::sin(lon),
          (n * (1.0 - kE2) + g.height_m) * std::sin(lat)};
}

Geodetic geodetic_from_ecef(const Ecef& e) {
  const double p = std::hypot(e.x_m, e.y_m);
  const double lon = std::atan2(e.y_m, e.x_m);
  double lat = std::atan2(e.z_m, p * (1.0 - kE2));
  double h = 0.0;
  for (int i = 0; i < 8; ++i) {  // converges to sub-micrometre in 3-4 steps near the surface
    const double s = std::sin(lat);
    const double n = kA / std::sqrt(1.0 - kE2 * s * s);
    h = p / std::cos(lat) - n;
    lat = std::atan2(e.z_m, p * (1.0 - kE2 * n / (n + h)));
  }
  return {lat / kDeg, lon / kDeg, h};
}

LocalTangentFrame::LocalTangentFrame(const Geodetic& origin)
    : origin_(origin), origin_ecef_(ecef_from_geodetic(origin)) {
  const double lat = origin.latitude_deg * kDeg;
  const double lon = origin.longitude_deg * kDeg;
  const double sl = std::sin(lat), cl = std::cos(lat), so = std::sin(lon), co = std::cos(lon);
  const double north[3] = {-sl * co, -sl * so, cl};
  const double east[3] = {-so, co, 0.0};
  const double down[3] = {-cl * co, -cl * so, -sl};
  for (int i = 0; i < 3; ++i) {
    r_[0][i] = north[i];
    r_[1][i] = east[i];
    r_[2][i] = down[i];
  }
}

Geodetic LocalTangentFrame::to_geodetic(const Ned& p) const {
  const double v[3] = {p.north_m, p.east_m, p.down_m};
  Ecef e = origin_ecef_;
  e.x_m += r_[0][0] * v[0] + r_[1][0] * v[1] + r_[2][0] * v[2];
  e.y_m += r_[0][1] * v[0] + r_[1][1] * v[1] + r_[2][1] * v[2];
  e.z_m += r_[0][2] * v[0] + r_[1][2] * v[1] + r_[2][2] * v[2];
  return geodetic_from_ecef(e);
}

Ned LocalTangentFrame::to_ned(const Geodetic& g) const {
  const Ecef e = ecef_from_geodetic(g);
  const double d[3] = {e.x_m - origin_ecef_.x_m, e.y_m - origin_ecef_.y_m,
                       e.z_m - origin_ecef_.z_m};
  Ned n;
  n.north_m = r_[0][0] * d[0] + r_[0][1] * d[1] + r_[0][2] * d[2];
  n.east_m = r_[1][0] * d[0] + r_[1][1] * d[1] + r_[1][2] * d[2];
  n.down_m = r_[2][0] * d[0] + r_[2][1] * d[1] + r_[2][2] * d[2];
  return n;
}

}  // namespace firmware_bridge::gnss
