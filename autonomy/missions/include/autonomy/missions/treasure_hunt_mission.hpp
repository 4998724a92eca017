#pragma once
// The treasure hunt of MBZIRC 2017 Challenge 3 for one picking MAV (paper Sec. 6.2,
// Fig. 10), a state machine at the control rate:
//
//   wait_for_control -> take_off -> explore <-> approach -> confirm -> sink
//       -> lift -> check_attached -> transfer -> (wait_in_front) -> search_drop_box
//       -> drop_over_box | drop_at_centre | safe_delivery -> leave_drop_zone -> explore
//   any airborne state -> return_home -> land_at_home -> done (battery, nothing left)
//
// - Explore: the spiral of exploration_pattern.hpp at 4 m, the exploration limits
//   (6 m/s); every detection joins the object list (object_list.hpp).
// - Approach the nearest available disk (moving ones intercepted: the navigation
//   target carries the object's velocity, as in Challenge 1) at the exploration
//   height; above it, confirm its colour and switch the perception to tracking
//   that colour (confirm). Not seen there within confirm_timeout_s, it leaves the
//   list (a false detection, or a moving disk gone on, found again as a new one).
// - Sink: visual servoing in the paper's cone, e_align < r1 + (r2 - r1)
//   max((min(h2, h) - h1) / (h2 - h1), 0), h the magnet's height above the disk; the
//   MAV descends only inside it. The descent stops when the gripper's rod switch
//   closes, when the laser-corrected height falls below the safety height (a rod
//   switch stuck open), or when the disk is not seen for lost_timeout_s; or when the
//   alignment cannot be reached for sink_timeout_s. Unseen for reacquire_after_s below
//   reacquire_height_m (drifted off it, out of the close view), the MAV climbs back
//   there over its last position and goes on when it sees it again. The magnet is on
//   from the sink on.
// - Lift to the exploration height; check with the attached-object detection that a
//   disk hangs from the gripper. A failed pick is retried (max_attempts per object),
//   then the object is skipped.
// - Carry to the drop zone at 8 m; while carrying, the attached check runs on and a
//   disk that falls (a weak magnet) is noticed: the mission goes back to find it.
// - Drop zone: wait in front while it is occupied (team), enter at 8 m, search the
//   box (a small square pattern) for box_search_timeout_s; found: descend to 1 m
//   above its rim and release; not found: release over the zone's centre; waited too
//   long in front: "safe delivery" just inside the zone's border. Then leave.
// - The magnet is never switched off outside the drop zone while a disk is held,
//   whatever the payload node says (a bus-off keeps the last command on the node).
// - Battery below return_battery_fraction: fly home and land.
// Every number is in models/autonomy/treasure_hunt_mission.yaml.
#include <array>
#include <filesystem>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "autonomy/missions/exploration_pattern.hpp"
#include "autonomy/missions/mission_io.hpp"
#include "autonomy/missions/object_list.hpp"
#include "autonomy/missions/relative_servo.hpp"

namespace autonomy::missions {

struct TreasureHuntParams {
  // Arena (the rules' coarse positions, field frame)
  SectorRect sector;                                  //!< where this MAV explores [m]
  std::array<double, 2> drop_zone_centre_world_m{};   //!< [m]
  double drop_zone_half_size_m = 2.0;                 //!< half side of the square drop zone [m]
  std::array<double, 2> wait_point_world_m{};         //!< in front of the drop zone [m]
  std::array<double, 2> start_zone_centre_world_m{};  //!< home: landing at the end [m]
  // Flight
  double takeoff_height_m = 1.5;
  double takeoff_climb_rate_m_s = 1.5;
  double takeoff_abort_tilt_rad = 0.35;
  double takeoff_retry_s = 1.0;
  double exploration_height_m = 4.0;   //!< paper: 4 m
  double lane_spacing_m = 5.0;         //!< spiral lanes [m]
  double border_margin_m = 2.0;        //!< spiral inside the sector's border [m]
  double waypoint_radius_m = 1.0;      //!< waypoint reached within [m]
  std::uint64_t exploration_seed = 1;  //!< random start of later rounds
  int max_exploration_rounds = 3;      //!< then go home if nothing is left
  double regain_control_interval_s = 1.0;
  // Picking
  double confirm_radius_m = 0.6;       //!< above the object within this: confirm [m]
  double confirm_max_speed_m_s = 0.5;  //!< and slower than this relative to it [m/s]
  double confirm_timeout_s = 2.0;      //!< no tracked sighting for this long: failed [s]
  double sink_r2_m = 0.48, sink_h2_m = 0.8, sink_h1_m = 0.4;  //!< the cone (paper)
  double disk_radius_m = 0.1;                                 //!< r: r1 = r1_fraction * r
  double sink_r1_fraction = 0.8;                              //!< paper: 20 % margin
  double sink_timeout_s = 12.0;      //!< alignment not reached this long: failed [s]
  double sink_fast_above_m = 1.5;    //!< magnet this high over the disk: normal climb limit [m]
  double sink_max_speed_m_s = 0.15;  //!< below h2, descend only this slow relative to the disk
  double lost_timeout_s = 4.0;       //!< object unseen this long while sinking: failed [s]
  double reacquire_after_s = 0.3;    //!< unseen this long low down: climb to see it again [s]
  RelativeServoParams servo;         //!< visual servoing of the descent
  RelativeServoParams box_servo;     //!< visual servoing over the drop box
  double reacquire_height_m = 1.5;   //!< the climb's height (body, laser-corrected) [m]
  double magnet_depth_m = 0.39;      //!< magnet face below the body origin [m]
  double disk_top_m = 0.02;          //!< disk top above the ground [m]
  double safety_height_m = 0.38;     //!< body origin never lower (laser-corrected) [m]
  double lift_check_height_m = 1.5;  //!< the attached check starts this high [m]
  double attached_check_s = 1.5;     //!< attached answers gathered this long [s]
  double attached_fraction = 0.6;    //!< share of "attached" answers for a pick [1]
  double drop_detect_s = 1.5;        //!< no disk seen hanging this long: it fell [s]
  // Delivery
  double transfer_height_m = 8.0;          //!< paper: enter the drop zone at 8 m
  double box_search_radius_m = 2.0;        //!< square search around the zone centre [m]
  double box_search_timeout_s = 15.0;      //!< paper: 15 s
  double box_search_dwell_s = 2.0;         //!< held steady at each search point this long [s]
  int box_confirmations = 3;               //!< sightings before descending to the box
  double drop_height_above_rim_m = 1.0;    //!< paper: 1 m
  double box_rim_height_m = 0.3;           //!< the box's walls [m]
  double drop_align_m = 0.25;              //!< release when this well over the target [m]
  double release_max_speed_m_s = 0.3;      //!< and slower than this [m/s]
  double box_max_tilt_rad = 0.09;          //!< box detections count only this level [rad]
  double box_max_speed_m_s = 1.0;          //!< and this slow [m/s]
  double box_servo_gain = 0.3;             //!< weight of each new box detection over it [1]
  double release_s = 1.0;                  //!< magnet off this long before leaving [s]
  double drop_zone_ignore_margin_m = 1.0;  //!< sightings this far around the zone ignored [m]
  double wait_timeout_s = 60.0;            //!< waiting in front this long: safe delivery [s]
  double safe_delivery_inset_m = 0.5;      //!< released this far inside the border [m]
  // Battery and home
  double return_battery_fraction = 0.15;  //!< go home below this charge [1]
  double home_arrival_radius_m = 1.0;
  ObjectListParams objects;

  static TreasureHuntParams load(const firmware_bridge::params::ParameterNode& root);
  static TreasureHuntParams load_file(const std::filesystem::path& path);
};

//! What the perception should do in the next frames.
struct PerceptionRequest {
  enum class Mode { all_colours, track_colour, drop_box, none } mode = Mode::all_colours;
  std::string colour;                 //!< track_colour
  std::array<double, 2> p_world_m{};  //!< track_colour: where the disk is
  bool attached_check = false;        //!< also run the attached-object check for `colour`
};

struct TreasureHuntInputs {
  MissionInputs base;                   //!< t, MAV state (z = laser-corrected height), FC, ...
  double height_above_ground_m = 0;     //!< laser-corrected height of the body origin [m]
  std::vector<ObjectSighting> objects;  //!< detections since the last step (field frame)
  std::optional<bool> attached;         //!< attached check of a frame since the last step
  std::optional<std::array<double, 2>> drop_box_world_m;  //!< a box detection since then
  //! That detection's centre relative to the body origin (field axes) and exposure time.
  std::optional<std::array<double, 2>> drop_box_from_body_m;
  double drop_box_stamp_s = 0;
  bool rod_switch_closed = false;  //!< the gripper's rod touches something
  bool payload_alive = true;       //!< the payload node's status arrives
  bool magnet_timed_out = false;   //!< a status since then: magnet forced off (command timeout)
  std::optional<double> battery_fraction;  //!< remaining charge (0..1) when known
  bool drop_zone_occupied = false;         //!< a teammate is in the drop zone
};

struct TreasureHuntOutputs {
  MissionOutputs base;
  bool magnet_on = false;
  PerceptionRequest perception;
  //! The object being approached or picked, where the mission aims at it (the descent's
  //! visual servo while images come): for the downlink and the live view.
  std::optional<TargetEstimate> target;
};

class TreasureHuntMission {
 public:
  enum class State {
    wait_for_control,
    take_off,
    explore,
    approach,
    confirm,
    sink,
    lift,
    check_attached,
    transfer,
    wait_in_front,
    search_drop_box,
    drop_over_box,
    drop_at_centre,
    safe_delivery,
    leave_drop_zone,
    return_home,
    land_at_home,
    regain_control,
    done
  };

  explicit TreasureHuntMission(const TreasureHuntParams& params);

  TreasureHuntOutputs step(const TreasureHuntInputs& in);

  State state() const { return state_; }
  static const char* name(State s);
  const ObjectList& objects() const { return objects_; }
  int delivered() const { return delivered_; }
  //! A disk may hang under the body now (after a contact, until the release).
  bool disk_may_hang() const;
  int failed_picks() const { return failed_picks_; }
  //! The cone's allowed horizontal error at magnet height `h_m` above the disk [m].
  double allowed_alignment_error_m(double h_m) const;

 private:
  void enter(State s, double t_s, TreasureHuntOutputs& out);
  void fly_to(const std::array<double, 2>& p, double z, planning::OperationMode mode,
              TreasureHuntOutputs& out, const std::array<double, 2>& v = {0, 0}) const;
  double distance_to(const TreasureHuntInputs& in, const std::array<double, 2>& p) const;
  //! The MAV's horizontal speed relative to the object's [m/s].
  double speed_relative_to(const TreasureHuntInputs& in, const KnownObject& o) const;
  //! Visual servoing: where the descent aims (position and velocity, field frame): the
  //! MAV's position plus the servo's offset, at the object's velocity plus the velocity
  //! error, while images come; else the object's predicted field position and velocity.
  std::pair<std::array<double, 2>, std::array<double, 2>> servo_target(const TreasureHuntInputs& in,
                                                                       const KnownObject& o) const;
  bool carrying_state() const;
  void note_sightings(const TreasureHuntInputs& in);
  bool check_authority(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void take_off(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void decide_next(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void explore(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void approach(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void confirm(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void sink(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void lift(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void check_attached(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void pick_failed(const TreasureHuntInputs& in, TreasureHuntOutputs& out, const char* why);
  bool disk_fell(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void transfer(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void wait_in_front(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void search_drop_box(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  bool steady_for_box(const TreasureHuntInputs& in) const;
  //! Descends to `release_height_m` over `p` (moving at `v`) and releases there, once
  //! within drop_align_m and slower than release_max_speed_m_s (`speed`: relative to the
  //! place; none: the MAV's own).
  void release_over(const TreasureHuntInputs& in, TreasureHuntOutputs& out,
                    const std::array<double, 2>& p, double release_height_m,
                    const std::array<double, 2>& v = {0, 0},
                    std::optional<double> speed = std::nullopt);
  //! Over the box: on the box servo's offset while it is fresh, else on the box's field
  //! position moved by each detection.
  void drop_over_box(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  //! The descent's servo carried to this step (before the step's sightings correct it).
  void advance_descent_servo(const TreasureHuntInputs& in);
  //! The box servo carried to this step and corrected by the step's box detection.
  void note_box(const TreasureHuntInputs& in);
  void leave_drop_zone(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  void return_home(const TreasureHuntInputs& in, TreasureHuntOutputs& out);
  bool inside_drop_zone(const std::array<double, 2>& p, double inset_m = 0) const;

  TreasureHuntParams p_;
  ObjectList objects_;
  RelativeServo servo_;
  RelativeServo box_servo_;
  ExplorationPattern pattern_;
  State state_ = State::wait_for_control;
  State resume_state_ = State::explore;  //!< after regaining control
  double entered_s_ = 0;
  double motors_requested_s_ = -1e300, control_requested_s_ = -1e300;
  std::optional<int> target_id_;  //!< the object approached, picked or carried
  std::string target_colour_;
  bool holding_ = false;  //!< a disk is believed to hang from the gripper
  double last_target_seen_s_ = -1e300;
  double last_attached_s_ = -1e300;
  //! Where a disk let go now would land: the MAV's position carried on by the fall [m].
  std::array<double, 2> landing_point(const TreasureHuntInputs& in) const;
  std::array<double, 2> last_attached_p_{};  //!< landing point when last seen hanging [m]
  std::array<double, 2> payload_heard_p_{};  //!< landing point when the node was last heard [m]
  double aligned_since_s_ = -1e300;
  double steady_since_s_ = -1;  //!< box search: steady at the current point since; < 0: not
  double sink_z_m_ = 0;         //!< the descending height target [m]
  int attached_yes_ = 0, attached_answers_ = 0;
  int box_sightings_ = 0;
  std::array<double, 2> box_world_m_{};
  std::size_t box_search_index_ = 0;
  bool released_ = false;
  double released_s_ = 0;
  int delivered_ = 0, failed_picks_ = 0;
  std::mt19937_64 rng_;
};

}  // namespace autonomy::missions
