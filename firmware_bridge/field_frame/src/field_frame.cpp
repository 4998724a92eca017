#include "firmware_bridge/field_frame/field_frame.hpp"

#include <cmath>
#include <numbers>

namespace firmware_bridge::field_frame {
namespace {
// FLU -> FRD flips y and z; the same matrix maps back.
const Eigen::Matrix3d kFluFrd = Eigen::Vector3d(1, -1, -1).asDiagonal();
}  // namespace

double wrap_pi(double a) {
  a = std::remainder(a, 2.0 * std::numbers::pi);
  return a <= -std::numbers::pi ? a + 2.0 * std::numbers::pi : a;
}

FieldFrame::FieldFrame(const gnss::Geodetic& origin, double x_bearing_rad)
    : tangent_(origin), x_bearing_rad_(x_bearing_rad) {
  const double c = std::cos(x_bearing_rad);
  const double s = std::sin(x_bearing_rad);
  r_ned_field_ << c, s, 0,  //
      s, -c, 0,             //
      0, 0, -1;
}

Eigen::Quaterniond FieldFrame::q_ned_frd(const Eigen::Quaterniond& q_field_flu) const {
  const Eigen::Matrix3d r = r_ned_field_ * q_field_flu.toRotationMatrix() * kFluFrd;
  return Eigen::Quaterniond(r).normalized();
}

Eigen::Quaterniond FieldFrame::q_field_flu(const Eigen::Quaterniond& q_ned_frd_in) const {
  const Eigen::Matrix3d r = r_ned_field_.transpose() * q_ned_frd_in.toRotationMatrix() * kFluFrd;
  return Eigen::Quaterniond(r).normalized();
}

double FieldFrame::bearing_from_field_yaw(double yaw_field_rad) const {
  return wrap_pi(x_bearing_rad_ - yaw_field_rad);
}

double FieldFrame::field_yaw_from_bearing(double bearing_rad) const {
  return wrap_pi(x_bearing_rad_ - bearing_rad);
}

gnss::Geodetic FieldFrame::geodetic_from_field(const Eigen::Vector3d& p_field_m) const {
  const Eigen::Vector3d n = ned_from_field(p_field_m);
  return tangent_.to_geodetic({n.x(), n.y(), n.z()});
}

Eigen::Vector3d FieldFrame::field_from_geodetic(const gnss::Geodetic& g) const {
  const gnss::Ned n = tangent_.to_ned(g);
  return field_from_ned({n.north_m, n.east_m, n.down_m});
}

}  // namespace firmware_bridge::field_frame
