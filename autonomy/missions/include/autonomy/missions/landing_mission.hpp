#pragma once
// The landing mission of MBZIRC 2017 Challenge 1 (paper Fig. 9 and Sec. 6.1).
//
//   take_off -> fly_to_search -> search -> rotate_to_target -> approach
//       -> final_descent -> touchdown (rotors off)
//
// - take off by arming the motors and climbing with movement control (not the
//   N1's take-off task, during which it refuses to stop the motors): a tilt past
//   takeoff_abort_tilt_rad before takeoff_height_m (a dead motor or ESC) stops the
//   motors while the MAV is still on the ground (event takeoff_failure, aborted);
// - take off with the flight controller's task, then fly at full speed to the
//   search point (field centre, 8 m) while yawing at 0.1 Hz;
// - on detection, yaw the front camera to the pattern; below 20 deg of yaw error
//   approach: intercept the pattern with its velocity, yaw on the target, and
//   within 5 m yaw along the flight direction;
// - descend on a glide path limited by distance, with no active descent while
//   the target is outside the 60 deg downward cone;
// - the landing decision needs relative position, relative height, relative
//   velocity and visibility inside their bounds; then descend to 40 cm below
//   the pattern until the foot switches fire, and switch the rotors off;
// - the switches alone do not decide a touchdown: the contact must also be where
//   the platform is (own height near the pattern's, horizontal offset to the
//   pattern small); a switch found closed high in the air is suspect and no
//   longer counts (event suspect_switch_N); a contact anywhere else (the ground
//   beside the vehicle) is rejected and the MAV climbs away to search again
//   (event touchdown_rejected), so the rotors never stop off the platform; the
//   final descent ends the same way when the own height drops below the
//   pattern's without a contact (event platform_missed);
// - after touchdown, while the N1 still has the rotors on (it refuses to disarm
//   on a moving platform and stops them by its own landing detection), feet that
//   leave the platform (sliding off its edge) or a tilt past touchdown_tip_tilt_rad
//   (tipping over it) mean climbing away, not pressing on;
// - a pattern lost for longer than lost_timeout_s aborts back to the search
//   point; foot switches firing before the decision (premature touchdown)
//   also switch the rotors off;
// - with no detection for search_timeout_s (when set) the MAV flies home and lands;
// - no landing decision without a GNSS fix (GPS health below
//   decision_min_gps_health): the MAV keeps following the pattern until it returns;
// - control authority lost in flight (the N1's compass failsafe, the pilot's
//   switch): the N1 holds; the mission asks for control again every
//   regain_control_interval_s and restarts from the search point when it has it.
// Every number is in models/autonomy/landing_mission.yaml.

#include <filesystem>
#include <string>

#include "autonomy/missions/mission_io.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::missions {

struct LandingMissionParams {
  std::array<double, 2> search_point_world_m{};  //!< where to search [m]
  double search_height_m = 8.0;                  //!< search altitude [m]
  double takeoff_height_m = 1.2;                 //!< take-off climbs vertically to this height [m]
  double takeoff_climb_rate_m_s = 1.5;           //!< at this rate [m/s]
  double takeoff_abort_tilt_rad = 0.35;          //!< tilt that aborts the take-off (20 deg) [rad]
  double takeoff_retry_s = 1.0;  //!< motors-on asked again after this long on the ground [s]
  double search_yaw_rate_rad_s = 0.628;  //!< rotation while searching (0.1 Hz) [rad/s]
  double search_arrival_radius_m = 1.0;  //!< search point reached within [m]
  double search_timeout_s = 0.0;  //!< fly home after this long without detection (0: never) [s]
  double rotate_yaw_tolerance_rad = 0.349;  //!< approach starts below this yaw error (20 deg) [rad]
  double yaw_along_flight_distance_m =
      5.0;                                 //!< closer than this, yaw along the flight direction [m]
  double min_speed_for_heading_m_s = 0.5;  //!< slower targets give no direction of travel [m/s]
  double glide_slope = 0.5;            //!< desired height above the pattern per metre of distance
  double approach_min_height_m = 1.0;  //!< glide path floor above the pattern [m]
  double descent_cone_half_angle_rad =
      1.047;  //!< no active descent outside this downward cone (60 deg) [rad]
  double decision_distance_m = 0.35;  //!< landing decision: horizontal offset below [m]
  double decision_height_m = 1.3;     //!< landing decision: height above the pattern below [m]
  double decision_relative_speed_m_s = 0.6;  //!< landing decision: relative speed below [m/s]
  double decision_yaw_error_rad = 0.35;  //!< landing decision: heading off the travel below [rad]
  double final_descent_depth_m = 0.4;    //!< final descent aims this far below the pattern [m]
  double final_descent_max_offset_m = 0.9;    //!< final descent only this close to the pattern [m]
  double lost_timeout_s = 1.0;                //!< abort when unseen for longer [s]
  double final_descent_blind_height_m = 0.5;  //!< below this above the pattern, fly on blind [m]
  double final_descent_blind_s = 1.5;         //!< that long beyond lost_timeout_s [s]
  int touchdown_switches = 2;                 //!< trusted foot switches closed for a touchdown
  double touchdown_height_tolerance_m =
      0.6;                              //!< touchdown: own height within this of the pattern [m]
  double touchdown_max_offset_m = 1.0;  //!< touchdown: horizontal offset to the pattern below [m]
  double suspect_switch_height_m =
      1.0;  //!< a switch closed this high above everything is suspect [m]
  double touchdown_contact_loss_s = 0.3;   //!< after touchdown, feet off this long: climb away [s]
  double touchdown_tip_tilt_rad = 0.35;    //!< after touchdown, tipping past this: climb away [rad]
  double touchdown_press_rate_m_s = 2.0;   //!< descent commanded after touchdown until rotors off
  double home_arrival_radius_m = 1.0;      //!< home reached within [m]
  int decision_min_gps_health = 1;         //!< landing decision: GPS health at least this
  double regain_control_interval_s = 1.0;  //!< authority lost: ask for it again this often [s]

  static LandingMissionParams load(const firmware_bridge::params::ParameterNode& root);
  static LandingMissionParams load_file(const std::filesystem::path& path);
};

class LandingMission {
 public:
  enum class State {
    wait_for_control,
    take_off,
    fly_to_search,
    search,
    rotate_to_target,
    approach,
    final_descent,
    touchdown,
    fly_home,
    land_at_home,
    regain_control,
    done
  };

  explicit LandingMission(const LandingMissionParams& params) : p_(params) {}

  //! One control period.
  MissionOutputs step(const MissionInputs& in);

  State state() const { return state_; }
  static const char* name(State s);
  //! Flight-controller time of the first detection, if any.
  std::optional<double> first_detection_s() const { return first_detection_s_; }

 private:
  void enter(State s, double t_s, MissionOutputs& out);
  bool target_fresh(const MissionInputs& in) const;
  //! What the foot switches say this period, read against the rest.
  enum class Contact { none, on_platform, elsewhere };
  Contact contact(const MissionInputs& in) const;
  int trusted_closed_switches(const MissionInputs& in) const;
  void press_on_platform(const MissionInputs& in, MissionOutputs& out);
  void note_suspect_switches(const MissionInputs& in, MissionOutputs& out);
  void reject_contact(const MissionInputs& in, MissionOutputs& out);
  bool check_authority(const MissionInputs& in, MissionOutputs& out);
  void regain_control(const MissionInputs& in, MissionOutputs& out);
  void take_off(const MissionInputs& in, MissionOutputs& out);
  bool final_descent_lost(const MissionInputs& in) const;
  void search_point_target(const MissionInputs& in, MissionOutputs& out) const;
  void approach_target(const MissionInputs& in, MissionOutputs& out, double z_world_m) const;
  bool landing_decision(const MissionInputs& in) const;
  double glide_height_m(const MissionInputs& in) const;

  LandingMissionParams p_;
  State state_ = State::wait_for_control;
  double state_since_s_ = 0.0;
  bool request_sent_ = false;
  std::array<double, 2> home_world_m_{};
  std::array<double, 3> hold_world_m_{};
  bool have_home_ = false;
  std::optional<double> first_detection_s_;
  double search_started_s_ = -1.0;
  std::string outcome_;
  std::array<bool, 8> suspect_switches_{};
  double control_requested_s_ = -1e300;
  double motors_requested_s_ = -1e300;
  double touchdown_contact_s_ = 0.0;  // last period with trusted feet closed, after touchdown
};

}  // namespace autonomy::missions
