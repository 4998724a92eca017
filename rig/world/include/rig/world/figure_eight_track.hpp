#pragma once
// The Challenge 1 figure eight: two circles of radius R whose centres are D
// apart (D > 2R), joined by the two internal common tangents, which cross at
// the track centre. Parametrised by arc length s in [0, length):
//
//   s = 0 at the tangent point on the left circle, heading through the centre
//   [0, 2l)            straight through the centre to the right circle    (l = sqrt(c^2 - R^2), c =
//   D/2) [2l, 2l + A)       right circle, counter-clockwise                     (A = R (2 pi - 2
//   beta), beta = acos(R/c)) [2l + A, 4l + A)   straight back through the centre [4l + A, 4l + 2A)
//   left circle, clockwise
//
// The frame of the track is the field frame rotated by `orientation_rad` about
// z and shifted to `centre_world_m`; the circle centres lie on its x axis.

#include <Eigen/Core>

namespace rig::world {

//! Geometry of the figure eight.
struct FigureEightGeometry {
  double circle_radius_m = 20.0;                             //!< R [m]
  double centre_distance_m = 55.0;                           //!< D [m], > 2R
  Eigen::Vector2d centre_world_m = Eigen::Vector2d::Zero();  //!< crossing point [m]
  double orientation_rad = 0.0;                              //!< direction of the centre line [rad]
};

//! A point of the track.
struct TrackPose {
  Eigen::Vector2d p_world_m = Eigen::Vector2d::Zero();  //!< position [m]
  double heading_rad = 0.0;                             //!< direction of travel from x [rad]
  double curvature_1_m = 0.0;                           //!< signed curvature (left positive) [1/m]
};

class FigureEightTrack {
 public:
  //! Throws std::invalid_argument unless D > 2R > 0.
  explicit FigureEightTrack(const FigureEightGeometry& geometry);

  //! Lap length [m].
  double length_m() const { return length_m_; }
  //! Pose at arc length `s_m` (wrapped into one lap).
  TrackPose pose_at(double s_m) const;
  const FigureEightGeometry& geometry() const { return geometry_; }

 private:
  TrackPose local_pose(double s_m) const;

  FigureEightGeometry geometry_;
  double half_distance_m_;  // c
  double tangent_m_;        // l
  double beta_rad_;         // acos(R / c)
  double arc_m_;            // A
  double length_m_;
};

}  // namespace rig::world
