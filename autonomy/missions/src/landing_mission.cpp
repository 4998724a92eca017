#include "autonomy/missions/landing_mission.hpp"

#include <algorithm>
#include <cmath>

namespace autonomy::missions {
namespace {

double horizontal_distance(const std::array<double, 3>& p, const std::array<double, 2>& q) {
  return std::hypot(q[0] - p[0], q[1] - p[1]);
}

bool airborne(FcStatus s) {
  return s == FcStatus::in_air;
}

}  // namespace

const char* LandingMission::name(State s) {
  switch (s) {
    case State::wait_for_control:
      return "wait_for_control";
    case State::take_off:
      return "take_off";
    case State::fly_to_search:
      return "fly_to_search";
    case State::search:
      return "search";
    case State::rotate_to_target:
      return "rotate_to_target";
    case State::approach:
      return "approach";
    case State::final_descent:
      return "final_descent";
    case State::touchdown:
      return "touchdown";
    case State::fly_home:
      return "fly_home";
    case State::land_at_home:
      return "land_at_home";
    case State::regain_control:
      return "regain_control";
    case State::done:
      return "done";
  }
  return "?";
}

void LandingMission::enter(State s, double t_s, MissionOutputs& out) {
  state_ = s;
  state_since_s_ = t_s;
  request_sent_ = false;
  out.events.push_back(std::string("enter_") + name(s));
}

bool LandingMission::target_fresh(const MissionInputs& in) const {
  // Lost only after lost_timeout_s without a detection: single frames without
  // one (motion, a glint, the other camera's view) do not end an approach.
  return in.target && in.t_s - in.target->last_seen_s <= p_.lost_timeout_s;
}

bool LandingMission::final_descent_lost(const MissionInputs& in) const {
  const double unseen_s = in.t_s - in.target->last_seen_s;
  if (unseen_s <= p_.lost_timeout_s) return false;
  // Close to the pattern the bottom camera cannot see it any more; the last
  // decimetres are flown on the filter's prediction until the feet touch.
  const double above_pattern_m = in.mav.p_world_m[2] - in.target->pattern_height_m;
  const bool blind_zone = above_pattern_m < p_.final_descent_blind_height_m;
  return !blind_zone || unseen_s > p_.lost_timeout_s + p_.final_descent_blind_s;
}

// A switch closed high above the ground and the pattern touches nothing: stuck
// or miswired. It stays suspect for the rest of the flight.
void LandingMission::note_suspect_switches(const MissionInputs& in, MissionOutputs& out) {
  const bool flying = in.fc_status == FcStatus::in_air || in.fc_status == FcStatus::taking_off;
  if (!in.foot_switches || !flying) return;
  double clearance_m = in.mav.p_world_m[2];
  if (in.target) clearance_m = std::min(clearance_m, clearance_m - in.target->pattern_height_m);
  if (clearance_m < p_.suspect_switch_height_m) return;
  for (std::size_t i = 0; i < suspect_switches_.size(); ++i) {
    if ((*in.foot_switches)[i] && !suspect_switches_[i]) {
      suspect_switches_[i] = true;
      out.events.push_back("suspect_switch_" + std::to_string(i));
    }
  }
}

int LandingMission::trusted_closed_switches(const MissionInputs& in) const {
  if (!in.foot_switches) return 0;
  int closed = 0;
  for (std::size_t i = 0; i < suspect_switches_.size(); ++i) {
    if ((*in.foot_switches)[i] && !suspect_switches_[i]) ++closed;
  }
  return closed;
}

// Enough trusted switches closed is a contact; it is a touchdown only where the
// platform is: the own height near the pattern's and the pattern close below.
LandingMission::Contact LandingMission::contact(const MissionInputs& in) const {
  if (trusted_closed_switches(in) < p_.touchdown_switches) return Contact::none;
  if (!in.target) return Contact::elsewhere;
  const double above_pattern_m = in.mav.p_world_m[2] - in.target->pattern_height_m;
  const double offset_m = horizontal_distance(in.mav.p_world_m, in.target->p_world_m);
  const bool at_platform = std::abs(above_pattern_m) < p_.touchdown_height_tolerance_m &&
                           offset_m < p_.touchdown_max_offset_m;
  return at_platform ? Contact::on_platform : Contact::elsewhere;
}

// Feet on something that is not the platform (the ground beside the vehicle, its
// edge): never rotors off there; climb away to the search point and try again.
void LandingMission::reject_contact(const MissionInputs& in, MissionOutputs& out) {
  out.events.push_back("touchdown_rejected");
  enter(State::fly_to_search, in.t_s, out);
  search_point_target(in, out);
}

// Rotors off is requested once (the paper's blue ring); pressing down keeps the
// MAV on the platform until the flight controller has them off (the red ring),
// by the request or by its own landing detection. Feet that leave the platform
// meanwhile (it slid off the edge of the moving vehicle) end the pressing: climb.
void LandingMission::press_on_platform(const MissionInputs& in, MissionOutputs& out) {
  if (!request_sent_) {
    out.request = FcRequest::motors_off;
    request_sent_ = true;
  }
  if (in.fc_status == FcStatus::standby) {
    out.events.push_back("rotors_off");
    outcome_ = "landed";
    enter(State::done, in.t_s, out);
    return;
  }
  if (trusted_closed_switches(in) >= p_.touchdown_switches) touchdown_contact_s_ = in.t_s;
  const bool feet_off = in.t_s - touchdown_contact_s_ > p_.touchdown_contact_loss_s;
  const bool tipping = in.tilt_rad > p_.touchdown_tip_tilt_rad;
  if (in.fc_status == FcStatus::in_air && (feet_off || tipping)) {
    out.events.push_back(tipping ? "touchdown_tipping" : "touchdown_lost");
    enter(State::fly_to_search, in.t_s, out);
    search_point_target(in, out);
    return;
  }
  out.climb_rate_m_s = -p_.touchdown_press_rate_m_s;
}

// In flight without authority (compass failsafe, pilot's switch) the N1 holds
// and ignores our commands: stop flying the plan and ask for control again.
bool LandingMission::check_authority(const MissionInputs& in, MissionOutputs& out) {
  switch (state_) {
    case State::fly_to_search:
    case State::search:
    case State::rotate_to_target:
    case State::approach:
    case State::final_descent:
    case State::fly_home:
      break;
    default:
      return false;
  }
  if (in.has_authority) return false;
  out.events.push_back("authority_lost");
  enter(State::regain_control, in.t_s, out);
  control_requested_s_ = -1e300;
  return true;
}

void LandingMission::regain_control(const MissionInputs& in, MissionOutputs& out) {
  if (in.has_authority) {
    out.events.push_back("authority_regained");
    enter(State::fly_to_search, in.t_s, out);
    search_point_target(in, out);
    return;
  }
  if (in.t_s - control_requested_s_ >= p_.regain_control_interval_s) {
    out.request = FcRequest::obtain_control;
    control_requested_s_ = in.t_s;
  }
}

void LandingMission::search_point_target(const MissionInputs& in, MissionOutputs& out) const {
  planning::NavigationTarget nav;
  nav.p_world_m = {p_.search_point_world_m[0], p_.search_point_world_m[1], p_.search_height_m};
  nav.yaw_rad = in.mav.yaw_rad;
  out.navigation = nav;
  out.mode = planning::OperationMode::kNormal;  // "at full speed"
  out.yaw_rate_rad_s = p_.search_yaw_rate_rad_s;
}

double LandingMission::glide_height_m(const MissionInputs& in) const {
  const auto& t = *in.target;
  const double distance = horizontal_distance(in.mav.p_world_m, t.p_world_m);
  const double above_pattern = in.mav.p_world_m[2] - t.pattern_height_m;
  double wanted =
      t.pattern_height_m + std::max(p_.approach_min_height_m, p_.glide_slope * distance);
  wanted = std::min(wanted, p_.search_height_m);
  // Outside the downward cone the pattern is too far to the side: do not descend actively.
  const bool in_cone =
      above_pattern > 0 && std::atan2(distance, above_pattern) <= p_.descent_cone_half_angle_rad;
  if (!in_cone) wanted = std::max(wanted, in.mav.p_world_m[2]);
  return wanted;
}

void LandingMission::approach_target(const MissionInputs& in, MissionOutputs& out,
                                     double z_world_m) const {
  const auto& t = *in.target;
  planning::NavigationTarget nav;
  nav.p_world_m = {t.p_world_m[0], t.p_world_m[1], z_world_m};
  nav.v_world_m_s = {t.v_world_m_s[0], t.v_world_m_s[1], 0.0};
  const double dx = t.p_world_m[0] - in.mav.p_world_m[0];
  const double dy = t.p_world_m[1] - in.mav.p_world_m[1];
  if (std::hypot(dx, dy) > p_.yaw_along_flight_distance_m) {
    nav.yaw_rad = std::atan2(dy, dx);  // front camera on the target
  } else {
    // Close in: along the flight direction, i.e. the target's direction of travel.
    const double speed = std::hypot(t.v_world_m_s[0], t.v_world_m_s[1]);
    nav.yaw_rad = speed > p_.min_speed_for_heading_m_s
                      ? std::atan2(t.v_world_m_s[1], t.v_world_m_s[0])
                      : in.mav.yaw_rad;
  }
  out.navigation = nav;
  out.mode = planning::OperationMode::kNormal;
}

bool LandingMission::landing_decision(const MissionInputs& in) const {
  const auto& t = *in.target;
  const double distance = horizontal_distance(in.mav.p_world_m, t.p_world_m);
  const double above = in.mav.p_world_m[2] - t.pattern_height_m;
  const double rel_speed = std::hypot(in.mav.v_world_m_s[0] - t.v_world_m_s[0],
                                      in.mav.v_world_m_s[1] - t.v_world_m_s[1]);
  // Relative orientation: heading along the vehicle's travel (the glide path turns the
  // MAV that way), so the feet land across the platform's length as the paper's did.
  const double target_speed = std::hypot(t.v_world_m_s[0], t.v_world_m_s[1]);
  const bool aligned =
      target_speed < p_.min_speed_for_heading_m_s ||
      std::abs(planning::wrap_angle(std::atan2(t.v_world_m_s[1], t.v_world_m_s[0]) -
                                    in.mav.yaw_rad)) < p_.decision_yaw_error_rad;
  // Visibility: the decision needs the pattern in the current frames.
  const bool gnss_fix = in.gps_health >= p_.decision_min_gps_health;
  return target_fresh(in) && t.visible && aligned && gnss_fix &&
         distance < p_.decision_distance_m && above < p_.decision_height_m &&
         rel_speed < p_.decision_relative_speed_m_s;
}

// Arm, then climb vertically with movement control. While the MAV is below the
// take-off height a tilt past the limit is a motor that does not lift: stop the
// motors (the N1 accepts it on the ground, in standby) and end the mission.
void LandingMission::take_off(const MissionInputs& in, MissionOutputs& out) {
  if (in.tilt_rad > p_.takeoff_abort_tilt_rad) {
    out.events.push_back("takeoff_failure");
    out.request = FcRequest::motors_off;
    outcome_ = "aborted";
    enter(State::done, in.t_s, out);
    return;
  }
  const bool on_ground = in.fc_status == FcStatus::standby;
  if (on_ground && in.t_s - motors_requested_s_ >= p_.takeoff_retry_s) {
    out.request = FcRequest::motors_on;  // again: "already on" is harmless, a lost ACK is not
    motors_requested_s_ = in.t_s;
  }
  out.climb_rate_m_s = p_.takeoff_climb_rate_m_s;
  if (airborne(in.fc_status) && in.mav.p_world_m[2] >= p_.takeoff_height_m) {
    enter(State::fly_to_search, in.t_s, out);
    search_point_target(in, out);
  }
}

MissionOutputs LandingMission::step(const MissionInputs& in) {
  MissionOutputs out;
  note_suspect_switches(in, out);
  check_authority(in, out);
  if (target_fresh(in) && !first_detection_s_) {
    first_detection_s_ = in.t_s;
    out.events.push_back("first_detection");
  }
  switch (state_) {
    case State::wait_for_control:
      if (!have_home_) {
        home_world_m_ = {in.mav.p_world_m[0], in.mav.p_world_m[1]};
        have_home_ = true;
      }
      if (in.has_authority) {
        enter(State::take_off, in.t_s, out);
      } else {
        out.request = FcRequest::obtain_control;
      }
      break;
    case State::take_off:
      take_off(in, out);
      break;
    case State::fly_to_search:
      search_point_target(in, out);
      if (target_fresh(in)) {
        enter(State::rotate_to_target, in.t_s, out);
      } else if (horizontal_distance(in.mav.p_world_m, p_.search_point_world_m) <
                     p_.search_arrival_radius_m &&
                 std::abs(in.mav.p_world_m[2] - p_.search_height_m) < p_.search_arrival_radius_m) {
        enter(State::search, in.t_s, out);
        if (search_started_s_ < 0) search_started_s_ = in.t_s;
      }
      break;
    case State::search:
      search_point_target(in, out);
      if (target_fresh(in)) {
        enter(State::rotate_to_target, in.t_s, out);
      } else if (p_.search_timeout_s > 0 && in.t_s - search_started_s_ > p_.search_timeout_s) {
        out.events.push_back("search_timeout");
        enter(State::fly_home, in.t_s, out);
      }
      break;
    case State::rotate_to_target: {
      if (!target_fresh(in)) {
        out.events.push_back("target_lost");
        enter(State::fly_to_search, in.t_s, out);
        search_point_target(in, out);
        break;
      }
      planning::NavigationTarget hold;
      if (!request_sent_) {  // brake to where we were when the pattern appeared
        hold_world_m_ = in.mav.p_world_m;
        request_sent_ = true;
      }
      hold.p_world_m = hold_world_m_;
      const auto& t = *in.target;
      hold.yaw_rad =
          std::atan2(t.p_world_m[1] - in.mav.p_world_m[1], t.p_world_m[0] - in.mav.p_world_m[0]);
      out.navigation = hold;
      // Close by, the approach yaws along the flight direction anyway: turning
      // the front camera to a pattern passing below would only lose time.
      const bool close =
          horizontal_distance(in.mav.p_world_m, t.p_world_m) < p_.yaw_along_flight_distance_m;
      if (close || std::abs(planning::wrap_angle(hold.yaw_rad - in.mav.yaw_rad)) <
                       p_.rotate_yaw_tolerance_rad) {
        enter(State::approach, in.t_s, out);
      }
      break;
    }
    case State::approach:
      if (contact(in) == Contact::elsewhere) {
        reject_contact(in, out);
        break;
      }
      if (contact(in) == Contact::on_platform) {
        out.events.push_back("premature_touchdown");
        enter(State::touchdown, in.t_s, out);
        press_on_platform(in, out);
        break;
      }
      if (!target_fresh(in)) {
        out.events.push_back("target_lost");
        enter(State::fly_to_search, in.t_s, out);
        search_point_target(in, out);
        break;
      }
      approach_target(in, out, glide_height_m(in));
      if (landing_decision(in)) {
        out.events.push_back("landing_decision");
        enter(State::final_descent, in.t_s, out);
      }
      break;
    case State::final_descent:
      if (contact(in) == Contact::elsewhere) {
        reject_contact(in, out);
        break;
      }
      if (contact(in) == Contact::on_platform) {
        enter(State::touchdown, in.t_s, out);
        touchdown_contact_s_ = in.t_s;
        press_on_platform(in, out);
        break;
      }
      if (in.target &&
          in.mav.p_world_m[2] - in.target->pattern_height_m < -p_.touchdown_height_tolerance_m) {
        // Below the platform's top with no contact: it went past the platform's side.
        out.events.push_back("platform_missed");
        enter(State::fly_to_search, in.t_s, out);
        search_point_target(in, out);
        break;
      }
      if (!in.target || final_descent_lost(in)) {
        out.events.push_back("target_lost");
        enter(State::fly_to_search, in.t_s, out);
        search_point_target(in, out);
        break;
      }
      if (horizontal_distance(in.mav.p_world_m, in.target->p_world_m) >
          p_.final_descent_max_offset_m) {
        // Not over the platform any more (the vehicle turned away, a gust): going
        // on down would put the feet beside it. Back to the glide path, decide again.
        out.events.push_back("descent_off_platform");
        enter(State::approach, in.t_s, out);
        approach_target(in, out, glide_height_m(in));
        break;
      }
      {
        // Descend until the feet touch (the paper): the aim stays at least
        // final_descent_depth_m below where the MAV is, so a height estimate a few
        // decimetres low near the platform (barometer, the last visual correction a
        // metre up) does not stop the descent just above it while the vehicle drives
        // out from under the MAV.
        const double z_world_m = std::min(in.target->pattern_height_m - p_.final_descent_depth_m,
                                          in.mav.p_world_m[2] - p_.final_descent_depth_m);
        approach_target(in, out, z_world_m);
      }
      break;
    case State::touchdown:
      press_on_platform(in, out);
      break;
    case State::fly_home: {
      planning::NavigationTarget home;
      home.p_world_m = {home_world_m_[0], home_world_m_[1], p_.search_height_m};
      home.yaw_rad = in.mav.yaw_rad;
      out.navigation = home;
      if (horizontal_distance(in.mav.p_world_m, home_world_m_) < p_.home_arrival_radius_m) {
        enter(State::land_at_home, in.t_s, out);
      }
      break;
    }
    case State::land_at_home:
      if (!request_sent_ && in.fc_status == FcStatus::in_air) {
        out.request = FcRequest::land;
        request_sent_ = true;
      }
      if (request_sent_ && in.fc_status == FcStatus::standby) {
        out.events.push_back("landed_at_home");
        enter(State::done, in.t_s, out);
        outcome_ = "landed_at_home";
      }
      break;
    case State::regain_control:
      regain_control(in, out);
      break;
    case State::done:
      out.finished = true;
      break;
  }
  if (state_ == State::done) {
    out.finished = true;
    out.outcome = outcome_.empty() ? "landed" : outcome_;
  }
  out.state = name(state_);
  return out;
}

}  // namespace autonomy::missions
