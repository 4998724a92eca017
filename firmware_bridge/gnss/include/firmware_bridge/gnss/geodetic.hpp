#pragma once
// WGS84 geodetic coordinates and a local north-east-down tangent frame around
// an origin (the arena's field frame), exact through ECEF (no flat-earth error).

namespace firmware_bridge::gnss {

//! A WGS84 position.
struct Geodetic {
  double latitude_deg = 0.0;   //!< [deg]
  double longitude_deg = 0.0;  //!< [deg]
  double height_m = 0.0;       //!< above the ellipsoid [m]
};

//! Earth-centred, earth-fixed coordinates [m].
struct Ecef {
  double x_m = 0.0;  //!< [m]
  double y_m = 0.0;  //!< [m]
  double z_m = 0.0;  //!< [m]
};

//! Local north/east/down offsets from an origin [m].
struct Ned {
  double north_m = 0.0;  //!< [m]
  double east_m = 0.0;   //!< [m]
  double down_m = 0.0;   //!< [m]
};

Ecef ecef_from_geodetic(const Geodetic& g);
//! Inverse of ecef_from_geodetic (iterative, converged to < 1 um).
Geodetic geodetic_from_ecef(const Ecef& e);

//! A tangent frame at a fixed origin.
class LocalTangentFrame {
 public:
  explicit LocalTangentFrame(const Geodetic& origin);
  //! Geodetic position of a local NED offset.
  Geodetic to_geodetic(const Ned& p) const;
  //! NED offset of a geodetic position.
  Ned to_ned(const Geodetic& g) const;
  const Geodetic& origin() const { return origin_; }

 private:
  Geodetic origin_;
  Ecef origin_ecef_;
  double r_[3][3];  // rows: north, east, down unit vectors in ECEF
};

}  // namespace firmware_bridge::gnss
