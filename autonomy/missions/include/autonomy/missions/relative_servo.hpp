#pragma once
// Visual servoing for the treasure hunt's descent: the disk's offset from the MAV
// (disk minus body origin, field axes), predicted between images from the
// velocities and corrected by each image at its exposure time, together with an
// estimate of the error of the flight controller's velocity.
//
// Why: the MAV's position estimate moves by 0.1-0.3 m from one GNSS epoch to the
// next, and its velocity errs by about 0.1 m/s for seconds (DJI quotes 0.2 m/s).
// Servoing on the disk's field position carries the first; servoing on the image's
// offset alone still drifts with the second: the MPC brings the *estimated*
// velocity to the target's, so the MAV moves at the error. The offset's drift
// between images is the velocity error, and a target velocity of the object's
// plus the estimated error makes the true relative velocity zero.
//
// Example:
//   RelativeServo servo(params);
//   servo.predict(t, v_mav, v_disk);           // every control step
//   servo.correct(image_stamp, p_from_body);   // every image of the disk
//   if (servo.fresh(t)) aim = p_mav + servo.offset_m(); v_aim = v_disk +
//   servo.velocity_error_m_s();
#include <array>
#include <deque>

namespace autonomy::missions {

struct RelativeServoParams {
  double position_gain = 0.5;  //!< share of an image's innovation taken into the offset [1]
  //! Rate at which the velocity error estimate follows the error the images imply (an
  //! image's innovation over the time since the previous one) [1/s]; at most all of it.
  double bias_gain_1_s = 2.0;
  double max_bias_m_s = 0.4;     //!< the velocity error estimate is clipped to this [m/s]
  double max_image_age_s = 0.5;  //!< older than this, the offset is not used [s]
};

class RelativeServo {
 public:
  explicit RelativeServo(RelativeServoParams p) : p_(p) {}

  //! Forgets the offset and the velocity error (a new descent at `t_s`).
  void reset(double t_s);
  //! Advances the offset to `t_s` with the MAV's estimated and the object's velocity.
  void predict(double t_s, const std::array<double, 2>& v_mav_m_s,
               const std::array<double, 2>& v_object_m_s);
  //! An image's offset (object minus body origin, field axes) exposed at `stamp_s`.
  void correct(double stamp_s, const std::array<double, 2>& p_from_body_m);
  //! An image at most max_image_age_s old has been taken in.
  bool fresh(double t_s) const;
  const std::array<double, 2>& offset_m() const { return offset_m_; }
  //! Estimated error of the MAV's velocity (estimate minus truth) [m/s].
  const std::array<double, 2>& velocity_error_m_s() const { return bias_m_s_; }
  //! The object's velocity relative to the MAV, the velocity error taken out [m/s].
  const std::array<double, 2>& relative_velocity_m_s() const { return v_relative_m_s_; }

 private:
  RelativeServoParams p_;
  bool initialised_ = false;
  double t_s_ = 0.0;
  double last_image_s_ = -1e300;
  std::array<double, 2> offset_m_{};
  std::array<double, 2> bias_m_s_{};
  std::array<double, 2> v_relative_m_s_{};  // last predicted relative velocity
  std::deque<std::pair<double, std::array<double, 2>>> history_;  // (t, offset) predicted
};

}  // namespace autonomy::missions
