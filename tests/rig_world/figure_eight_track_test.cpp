// The track against plane geometry: the lap length of two circles joined by
// their internal tangents, continuity of position and heading, arcs on the
// circles, straights through the centre.
#include "rig/world/figure_eight_track.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rig::world {
namespace {

FigureEightGeometry mbzirc() {
  FigureEightGeometry g;
  g.circle_radius_m = 20.0;
  g.centre_distance_m = 55.0;
  return g;
}

TEST(FigureEightTrack, LapLengthIsTheTangentsPlusTheOuterArcs) {
  // Independent construction: tangent length from the crossing point sqrt(c^2 - R^2);
  // the arc left out on each circle subtends 2*acos(R/c) (its chord faces the crossing).
  const double c = 27.5;
  const double r = 20.0;
  const double expected =
      4.0 * std::sqrt(c * c - r * r) + 2.0 * r * (2.0 * std::numbers::pi - 2.0 * std::acos(r / c));
  FigureEightTrack track(mbzirc());
  EXPECT_NEAR(track.length_m(), expected, 1e-9);
  // And by walking it: the sum of 1 cm chords.
  double walked = 0.0;
  Eigen::Vector2d last = track.pose_at(0.0).p_world_m;
  for (int i = 1; i <= 30000; ++i) {
    const Eigen::Vector2d p = track.pose_at(track.length_m() * i / 30000.0).p_world_m;
    walked += (p - last).norm();
    last = p;
  }
  EXPECT_NEAR(walked, expected, expected * 1e-5);
}

TEST(FigureEightTrack, PositionAndHeadingAreContinuousAndHeadingIsTheDirectionOfTravel) {
  FigureEightTrack track(mbzirc());
  const double ds = 0.001;
  for (double s = 0.0; s < track.length_m(); s += 0.37) {
    const TrackPose a = track.pose_at(s);
    const TrackPose b = track.pose_at(s + ds);
    EXPECT_NEAR((b.p_world_m - a.p_world_m).norm(), ds, 1e-6) << "s " << s;
    const Eigen::Vector2d dir = (b.p_world_m - a.p_world_m) / ds;
    const double heading = std::atan2(dir.y(), dir.x());
    EXPECT_NEAR(std::remainder(heading - a.heading_rad, 2 * std::numbers::pi), 0.0, 1e-3) << s;
  }
}

TEST(FigureEightTrack, CurvedPartsLieOnTheCirclesAndStraightsCrossTheCentre) {
  FigureEightGeometry g = mbzirc();
  g.centre_world_m = {5.0, -3.0};
  g.orientation_rad = 0.4;
  FigureEightTrack track(g);
  const Eigen::Vector2d axis(std::cos(0.4), std::sin(0.4));
  const Eigen::Vector2d right = g.centre_world_m + 27.5 * axis;
  const Eigen::Vector2d left = g.centre_world_m - 27.5 * axis;
  int on_circle = 0;
  double closest_to_centre = 1e9;
  for (double s = 0.0; s < track.length_m(); s += 0.1) {
    const TrackPose p = track.pose_at(s);
    if (p.curvature_1_m > 0) {
      EXPECT_NEAR((p.p_world_m - right).norm(), 20.0, 1e-9);
      ++on_circle;
    } else if (p.curvature_1_m < 0) {
      EXPECT_NEAR((p.p_world_m - left).norm(), 20.0, 1e-9);
      ++on_circle;
    } else {
      // On a straight, the distance to each centre is at least R (tangent lines).
      EXPECT_GE((p.p_world_m - right).norm(), 20.0 - 1e-9);
      EXPECT_GE((p.p_world_m - left).norm(), 20.0 - 1e-9);
    }
    closest_to_centre = std::min(closest_to_centre, (p.p_world_m - g.centre_world_m).norm());
  }
  EXPECT_GT(on_circle, 0);
  EXPECT_LT(closest_to_centre, 0.06);
}

TEST(FigureEightTrack, RejectsOverlappingCircles) {
  FigureEightGeometry g = mbzirc();
  g.centre_distance_m = 39.0;
  EXPECT_THROW(FigureEightTrack{g}, std::invalid_argument);
}

}  // namespace
}  // namespace rig::world
