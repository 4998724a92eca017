#pragma once
// Laser height correction (paper Sec. 5.3 "Laser Height Correction", Fig. 16):
// the barometer is locally consistent but drifts; the down-looking LIDAR gives a
// drift-free height above the ground between 0.1 and 6 m. An offset between the
// two corrects the barometer, and is kept where the laser is not usable (higher
// up, over the drop box's rim).
//
// The paper's MAV trusted low but valid-looking ranges in bright sunlight above
// 6 m and climbed until it met the 20 m ceiling (Sec. 7). Here a range counts only
//  1. attitude-corrected (range along the body's down axis times its vertical
//     component, plus the mount's depth below the body origin) inside the gate;
//  2. when the offset it implies lies within gate_m (+ drift_rate x time since the
//     last accepted range) of the current offset: a false return moves the laser
//     height, the barometer does not move with it;
//  3. a new offset (at start, or after the ground really changed) is taken only
//     from relock_samples consecutive rejected ranges that agree with each other
//     within relock_spread_m, whose laser height moved like the barometer's height
//     and like the commanded climb, and whose corrected height is below
//     relock_max_height_m (where sunlight does not corrupt the receiver), and that
//     differs from a valid offset by at most relock_max_jump_m;
//  4. while a disk hangs from the gripper, no range shorter than payload_reach_m (the
//     disk swinging into the beam gives steady, agreeing, low ranges: found in flight,
//     where it relocked the offset 7 m low at 8 m and the MAV climbed to 14.5 m).
// Sunlight returns are random (the rig: 0.3-3 m at about 5 Hz): they agree neither
// with the barometer nor with each other, so they never move the offset.
#include <array>
#include <deque>

namespace firmware_bridge::params {
class ParameterNode;
}

namespace autonomy::estimation {

struct LaserHeightParams {
  double min_range_m = 0.1;                //!< shorter vertical ranges are not used [m]
  double max_range_m = 6.0;                //!< longer ones are not used (sunlight, paper) [m]
  double mount_depth_m = 0.05;             //!< LIDAR below the body origin along body down [m]
  double gate_m = 0.5;                     //!< offset innovation accepted [m]
  double drift_rate_m_s = 0.02;            //!< the gate grows this fast without ranges [m/s]
  double time_constant_s = 0.5;            //!< the offset follows accepted ranges this fast [s]
  int relock_samples = 10;                 //!< consecutive agreeing ranges for a new offset [1]
  double relock_spread_m = 0.15;           //!< their offsets within this of their median [m]
  double relock_max_height_m = 4.0;        //!< a new offset only this low (corrected) [m]
  double relock_motion_tolerance_m = 0.2;  //!< laser vs barometer and commanded motion [m]
  double relock_max_jump_m = 1.0;          //!< a new offset at most this far from a valid one [m]
  double payload_reach_m = 0.6;            //!< with a payload hanging, shorter ranges may be it [m]
  //! Reads the `laser_height` section of models/autonomy/estimation.yaml.
  static LaserHeightParams load(const firmware_bridge::params::ParameterNode& node);
};

//! One LIDAR range with what the flight controller said at its time.
struct LaserRange {
  double stamp_s = 0;                                    //!< measurement time [s]
  double range_m = 0;                                    //!< along the LIDAR's axis [m]
  bool valid_return = true;                              //!< the sensor reported a return
  double baro_height_m = 0;                              //!< barometric height then [m]
  std::array<double, 4> q_body_to_ned_wxyz{1, 0, 0, 0};  //!< attitude then
  double commanded_climb_m_s = 0;                        //!< the climb asked for then [m/s]
};

enum class LaserUpdate {
  kAccepted = 0,
  kRelocked = 1,       //!< a new offset from agreeing ranges
  kOutOfRange = -1,    //!< outside [min_range_m, max_range_m] or no return
  kInconsistent = -2,  //!< offset innovation beyond the gate
  kInvalid = -3,       //!< non-finite input, or the sensor looking sideways
};

class LaserHeightCorrection {
 public:
  explicit LaserHeightCorrection(LaserHeightParams params) : params_(params) {}

  LaserUpdate update(const LaserRange& m);
  //! A disk hangs from the gripper: it can swing into the beam (ranges below
  //! payload_reach_m are then not the ground).
  void set_payload_hanging(bool hanging) { payload_hanging_ = hanging; }
  bool valid() const { return valid_; }
  double offset_m() const { return offset_m_; }
  //! Height of the body origin above the ground from the barometer [m].
  double corrected_height_m(double baro_height_m) const { return baro_height_m + offset_m_; }
  //! The last range's attitude-corrected height of the body origin, or NaN [m].
  double last_laser_height_m() const { return last_laser_height_m_; }
  long rejected() const { return rejected_; }

 private:
  struct Candidate {
    double stamp_s, offset_m, laser_height_m, baro_height_m, commanded_climb_m_s;
  };
  bool relock_agrees() const;

  LaserHeightParams params_;
  bool valid_ = false;
  double offset_m_ = 0;
  double last_accepted_s_ = 0;
  double last_laser_height_m_ = 0;
  long rejected_ = 0;
  bool payload_hanging_ = false;
  std::deque<Candidate> candidates_;
};

}  // namespace autonomy::estimation
