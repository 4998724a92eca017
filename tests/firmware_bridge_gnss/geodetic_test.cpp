// Geodetic conversions against WGS84 definitions.
#include "firmware_bridge/gnss/geodetic.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace firmware_bridge::gnss {
namespace {

TEST(Geodetic, EquatorAndPoleOnTheEllipsoid) {
  const Ecef e = ecef_from_geodetic({0.0, 0.0, 0.0});
  EXPECT_NEAR(e.x_m, 6378137.0, 1e-6);
  const Ecef p = ecef_from_geodetic({90.0, 0.0, 0.0});
  EXPECT_NEAR(p.z_m, 6356752.314245, 1e-5);  // WGS84 semi-minor axis
}

TEST(Geodetic, EcefRoundTrip) {
  for (const Geodetic g :
       {Geodetic{24.4, 54.4, 10.0}, Geodetic{-33.9, 151.2, 1000.0}, Geodetic{78.2, -15.6, -30.0}}) {
    const Geodetic r = geodetic_from_ecef(ecef_from_geodetic(g));
    EXPECT_NEAR(r.latitude_deg, g.latitude_deg, 1e-11);
    EXPECT_NEAR(r.longitude_deg, g.longitude_deg, 1e-11);
    EXPECT_NEAR(r.height_m, g.height_m, 1e-6);
  }
}

TEST(LocalTangentFrame, OffsetsMatchTheMeridianAndParallelRadii) {
  const Geodetic origin{24.4, 54.4, 5.0};
  const LocalTangentFrame frame(origin);
  const double lat = origin.latitude_deg * M_PI / 180.0;
  const double e2 = 6.69437999014e-3;
  const double w = std::sqrt(1.0 - e2 * std::sin(lat) * std::sin(lat));
  const double m = 6378137.0 * (1.0 - e2) / (w * w * w);  // meridian radius
  const double n = 6378137.0 / w;                         // prime vertical radius
  const Geodetic g = frame.to_geodetic({10.0, 20.0, -3.0});
  EXPECT_NEAR((g.latitude_deg - origin.latitude_deg) * M_PI / 180.0 * (m + 5.0), 10.0, 1e-4);
  EXPECT_NEAR((g.longitude_deg - origin.longitude_deg) * M_PI / 180.0 * (n + 5.0) * std::cos(lat),
              20.0, 1e-4);
  EXPECT_NEAR(g.height_m, 8.0, 1e-4);
  const Ned back = frame.to_ned(g);
  EXPECT_NEAR(back.north_m, 10.0, 1e-6);
  EXPECT_NEAR(back.east_m, 20.0, 1e-6);
  EXPECT_NEAR(back.down_m, -3.0, 1e-6);
}

}  // namespace
}  // namespace firmware_bridge::gnss
