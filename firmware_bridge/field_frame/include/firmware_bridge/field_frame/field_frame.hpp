#pragma once
// The arena's field frame and how it maps to what a flight controller and a
// GNSS receiver speak. The field frame (paper: field-centric) has its origin
// at the arena centre, x and y on the ground, z up; its x axis points along a
// compass bearing. Bodies in the field frame are forward-left-up (FLU); the
// DJI flight controller speaks north-east-down (NED) and forward-right-down
// (FRD). One class for both ends, so the rig's emulator and the autonomy's
// driver cannot disagree about a sign.
//
//   NED = x (cos b, sin b, 0) + y (sin b, -cos b, 0) + z (0, 0, -1),  b = bearing of x

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "firmware_bridge/gnss/geodetic.hpp"

namespace firmware_bridge::field_frame {

class FieldFrame {
 public:
  //! `origin` is the field centre on the ground; `x_bearing_rad` the compass
  //! bearing of field x (clockwise from north; pi/2 makes the field frame ENU).
  FieldFrame(const gnss::Geodetic& origin, double x_bearing_rad);

  //! Field-frame vector -> NED vector (positions relative to the origin, velocities).
  Eigen::Vector3d ned_from_field(const Eigen::Vector3d& v_field) const {
    return r_ned_field_ * v_field;
  }
  Eigen::Vector3d field_from_ned(const Eigen::Vector3d& v_ned) const {
    return r_ned_field_.transpose() * v_ned;
  }

  //! Attitude: field/FLU -> NED/FRD (the DJI broadcast's quaternion) and back.
  Eigen::Quaterniond q_ned_frd(const Eigen::Quaterniond& q_field_flu) const;
  Eigen::Quaterniond q_field_flu(const Eigen::Quaterniond& q_ned_frd) const;
  //! Body rates FLU <-> FRD.
  static Eigen::Vector3d frd_from_flu(const Eigen::Vector3d& w_flu) {
    return {w_flu.x(), -w_flu.y(), -w_flu.z()};
  }
  static Eigen::Vector3d flu_from_frd(const Eigen::Vector3d& w_frd) { return frd_from_flu(w_frd); }

  //! Heading: field yaw (counter-clockwise about +z from field x) <-> compass bearing.
  double bearing_from_field_yaw(double yaw_field_rad) const;
  double field_yaw_from_bearing(double bearing_rad) const;

  //! Geodetic position of a field point, and back (exact through ECEF).
  gnss::Geodetic geodetic_from_field(const Eigen::Vector3d& p_field_m) const;
  Eigen::Vector3d field_from_geodetic(const gnss::Geodetic& g) const;

  const gnss::Geodetic& origin() const { return tangent_.origin(); }
  double x_bearing_rad() const { return x_bearing_rad_; }

 private:
  gnss::LocalTangentFrame tangent_;
  double x_bearing_rad_;
  Eigen::Matrix3d r_ned_field_;
};

//! Wraps an angle to (-pi, pi].
double wrap_pi(double angle_rad);

}  // namespace firmware_bridge::field_frame
