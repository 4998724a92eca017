#include "autonomy/missions/treasure_hunt_mission.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace autonomy::missions {

namespace {
bool airborne(FcStatus s) {
  return s == FcStatus::taking_off || s == FcStatus::in_air || s == FcStatus::landing;
}
double hypot2(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}
}  // namespace

const char* TreasureHuntMission::name(State s) {
  switch (s) {
    case State::wait_for_control:
      return "wait_for_control";
    case State::take_off:
      return "take_off";
    case State::explore:
      return "explore";
    case State::approach:
      return "approach";
    case State::confirm:
      return "confirm";
    case State::sink:
      return "sink";
    case State::lift:
      return "lift";
    case State::check_attached:
      return "check_attached";
    case State::transfer:
      return "transfer";
    case State::wait_in_front:
      return "wait_in_front";
    case State::search_drop_box:
      return "search_drop_box";
    case State::drop_over_box:
      return "drop_over_box";
    case State::drop_at_centre:
      return "drop_at_centre";
    case State::safe_delivery:
      return "safe_delivery";
    case State::leave_drop_zone:
      return "leave_drop_zone";
    case State::return_home:
      return "return_home";
    case State::land_at_home:
      return "land_at_home";
    case State::regain_control:
      return "regain_control";
    case State::done:
      return "done";
  }
  return "?";
}

TreasureHuntMission::TreasureHuntMission(const TreasureHuntParams& params)
    : p_(params),
      objects_(params.objects),
      servo_(params.servo),
      box_servo_(params.box_servo),
      pattern_(spiral_waypoints(params.sector, params.lane_spacing_m, params.border_margin_m),
               params.exploration_seed),
      rng_(params.exploration_seed + 1) {}

double TreasureHuntMission::allowed_alignment_error_m(double h_m) const {
  const double r1 = p_.sink_r1_fraction * p_.disk_radius_m;
  const double k =
      std::max((std::min(p_.sink_h2_m, h_m) - p_.sink_h1_m) / (p_.sink_h2_m - p_.sink_h1_m), 0.0);
  return r1 + (p_.sink_r2_m - r1) * k;
}

void TreasureHuntMission::enter(State s, double t_s, TreasureHuntOutputs& out) {
  out.base.events.push_back(std::string("state ") + name(state_) + " -> " + name(s));
  state_ = s;
  entered_s_ = t_s;
}

void TreasureHuntMission::fly_to(const std::array<double, 2>& p, double z,
                                 planning::OperationMode mode, TreasureHuntOutputs& out,
                                 const std::array<double, 2>& v) const {
  planning::NavigationTarget nav;
  nav.p_world_m = {p[0], p[1], z};
  nav.v_world_m_s = {v[0], v[1], 0.0};
  nav.yaw_rad = 0.0;  // the down-looking camera needs no heading; keep the field's
  out.base.navigation = nav;
  out.base.mode = mode;
}

double TreasureHuntMission::speed_relative_to(const TreasureHuntInputs& in,
                                              const KnownObject& o) const {
  return std::hypot(in.base.mav.v_world_m_s[0] - o.v_world_m_s[0],
                    in.base.mav.v_world_m_s[1] - o.v_world_m_s[1]);
}

std::pair<std::array<double, 2>, std::array<double, 2>> TreasureHuntMission::servo_target(
    const TreasureHuntInputs& in, const KnownObject& o) const {
  const double t = in.base.t_s;
  if (!servo_.fresh(t)) return {o.predicted(t), o.v_world_m_s};
  const auto& p = in.base.mav.p_world_m;
  const auto& offset = servo_.offset_m();
  const auto& error = servo_.velocity_error_m_s();
  return {{p[0] + offset[0], p[1] + offset[1]},
          {o.v_world_m_s[0] + error[0], o.v_world_m_s[1] + error[1]}};
}

double TreasureHuntMission::distance_to(const TreasureHuntInputs& in,
                                        const std::array<double, 2>& p) const {
  return hypot2({in.base.mav.p_world_m[0], in.base.mav.p_world_m[1]}, p);
}

bool TreasureHuntMission::inside_drop_zone(const std::array<double, 2>& p, double inset_m) const {
  const double h = p_.drop_zone_half_size_m - inset_m;
  return std::fabs(p[0] - p_.drop_zone_centre_world_m[0]) <= h &&
         std::fabs(p[1] - p_.drop_zone_centre_world_m[1]) <= h;
}

bool TreasureHuntMission::disk_may_hang() const {
  return state_ == State::lift || state_ == State::check_attached || carrying_state() ||
         (holding_ && !released_);
}

bool TreasureHuntMission::carrying_state() const {
  switch (state_) {
    case State::transfer:
    case State::wait_in_front:
    case State::search_drop_box:
    case State::drop_over_box:
    case State::drop_at_centre:
    case State::safe_delivery:
      return !released_;
    default:
      return false;
  }
}

void TreasureHuntMission::note_sightings(const TreasureHuntInputs& in) {
  for (const ObjectSighting& s : in.objects) {
    // What lies in the drop zone has been delivered (or fell there): not to be picked.
    if (inside_drop_zone(s.p_world_m, -p_.drop_zone_ignore_margin_m)) continue;
    const int id = objects_.add(s);
    if (!target_id_ || id != *target_id_) continue;
    last_target_seen_s_ = std::max(last_target_seen_s_, s.stamp_s);
    if (state_ == State::sink && s.p_from_body_m) servo_.correct(s.stamp_s, *s.p_from_body_m);
  }
}

bool TreasureHuntMission::check_authority(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  switch (state_) {
    case State::wait_for_control:
    case State::take_off:
    case State::regain_control:
    case State::land_at_home:
    case State::done:
      return false;
    default:
      break;
  }
  if (in.base.has_authority) return false;
  out.base.events.push_back("authority_lost");
  resume_state_ = holding_ ? State::transfer : State::explore;
  enter(State::regain_control, in.base.t_s, out);
  control_requested_s_ = -1e300;
  return true;
}

void TreasureHuntMission::take_off(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  if (in.base.tilt_rad > p_.takeoff_abort_tilt_rad) {
    out.base.events.push_back("takeoff_failure");
    out.base.request = FcRequest::motors_off;
    out.base.outcome = "aborted";
    out.base.finished = true;
    enter(State::done, in.base.t_s, out);
    return;
  }
  if (in.base.fc_status == FcStatus::standby &&
      in.base.t_s - motors_requested_s_ >= p_.takeoff_retry_s) {
    out.base.request = FcRequest::motors_on;
    motors_requested_s_ = in.base.t_s;
  }
  out.base.climb_rate_m_s = p_.takeoff_climb_rate_m_s;
  if (airborne(in.base.fc_status) && in.height_above_ground_m >= p_.takeoff_height_m)
    decide_next(in, out);
}

void TreasureHuntMission::decide_next(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  const double t = in.base.t_s;
  if (in.battery_fraction && *in.battery_fraction < p_.return_battery_fraction) {
    out.base.events.push_back("battery_low");
    enter(State::return_home, t, out);
    return;
  }
  if (holding_) {
    enter(State::transfer, t, out);
    return;
  }
  const auto next =
      objects_.nearest_available({in.base.mav.p_world_m[0], in.base.mav.p_world_m[1]}, t);
  if (next) {
    target_id_ = next;
    target_colour_ = objects_.get(*next)->colour;
    enter(State::approach, t, out);
    return;
  }
  target_id_.reset();
  if (pattern_.rounds_completed() >= p_.max_exploration_rounds) {
    out.base.events.push_back("nothing_left");
    enter(State::return_home, t, out);
    return;
  }
  enter(State::explore, t, out);
}

void TreasureHuntMission::explore(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  // "Immediately after object detection, we approach the closest object."
  if (objects_.available_count() > 0 || pattern_.rounds_completed() >= p_.max_exploration_rounds) {
    pattern_.leave_at({in.base.mav.p_world_m[0], in.base.mav.p_world_m[1]});
    decide_next(in, out);
    return;
  }
  if (distance_to(in, pattern_.current()) < p_.waypoint_radius_m &&
      std::fabs(in.base.mav.p_world_m[2] - p_.exploration_height_m) < 1.0)
    pattern_.advance();
  fly_to(pattern_.current(), p_.exploration_height_m, planning::OperationMode::kExploration, out);
}

void TreasureHuntMission::approach(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  const KnownObject* o = target_id_ ? objects_.get(*target_id_) : nullptr;
  if (!o || o->status != ObjectStatus::available) {
    decide_next(in, out);
    return;
  }
  const auto p = o->predicted(in.base.t_s);
  fly_to(p, p_.exploration_height_m, planning::OperationMode::kNormal, out, o->v_world_m_s);
  const double relative_speed = speed_relative_to(in, *o);
  if (distance_to(in, p) < p_.confirm_radius_m && relative_speed < p_.confirm_max_speed_m_s) {
    last_target_seen_s_ = -1e300;
    enter(State::confirm, in.base.t_s, out);
  }
}

void TreasureHuntMission::confirm(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  const KnownObject* o = objects_.get(*target_id_);
  const auto p = o->predicted(in.base.t_s);
  fly_to(p, p_.exploration_height_m, planning::OperationMode::kPicking, out, o->v_world_m_s);
  if (last_target_seen_s_ >= entered_s_) {
    out.base.events.push_back("confirmed " + o->colour + " #" + std::to_string(o->id));
    aligned_since_s_ = in.base.t_s;
    servo_.reset(in.base.t_s);
    enter(State::sink, in.base.t_s, out);
  } else if (in.base.t_s - entered_s_ > p_.confirm_timeout_s) {
    // Hovering over where it was, the colour is not there: a false detection, or a
    // moving disk gone on. Nothing was tried: the object leaves the list, no retry.
    char text[128];
    std::snprintf(text, sizeof text, "not_confirmed #%d %s at (%.2f, %.2f), %d sightings",
                  *target_id_, o->colour.c_str(), p[0], p[1], o->sightings);
    out.base.events.push_back(text);
    objects_.not_found(*target_id_, in.base.t_s);
    target_id_.reset();
    decide_next(in, out);
  }
}

void TreasureHuntMission::sink(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  const double t = in.base.t_s;
  const KnownObject* o = objects_.get(*target_id_);
  out.magnet_on = true;
  if (in.rod_switch_closed || in.height_above_ground_m < p_.safety_height_m) {
    out.base.events.push_back(in.rod_switch_closed ? "contact" : "safety_height");
    enter(State::lift, t, out);
    lift(in, out);
    return;
  }
  const double unseen_s = t - std::max(last_target_seen_s_, entered_s_);
  if (unseen_s > p_.lost_timeout_s) {
    pick_failed(in, out, "object_lost");
    return;
  }
  const auto p = o->predicted(t);
  if (unseen_s > p_.reacquire_after_s && in.height_above_ground_m < p_.reacquire_height_m) {
    // Out of the close view: back up over where it was seen until it is seen again.
    fly_to(p, p_.reacquire_height_m, planning::OperationMode::kPicking, out, o->v_world_m_s);
    aligned_since_s_ = t;
    return;
  }
  const double h = in.height_above_ground_m - p_.magnet_depth_m - p_.disk_top_m;
  // The flight controller's velocity errs by about 0.1 m/s: while images come, the
  // servo's relative velocity (that error taken out) says how still the MAV is.
  const double relative_speed = servo_.fresh(t) ? std::hypot(servo_.relative_velocity_m_s()[0],
                                                             servo_.relative_velocity_m_s()[1])
                                                : speed_relative_to(in, *o);
  const auto [aim, aim_velocity] = servo_target(in, *o);
  out.target = TargetEstimate{aim, aim_velocity, 0.0, 0.0, servo_.fresh(t), last_target_seen_s_};
  const bool aligned = distance_to(in, aim) < allowed_alignment_error_m(h) &&
                       (h > p_.sink_h2_m || relative_speed < p_.sink_max_speed_m_s);
  if (aligned) aligned_since_s_ = t;
  if (t - aligned_since_s_ > p_.sink_timeout_s) {
    pick_failed(in, out, "not_aligned");
    return;
  }
  // Inside the cone: down towards (not past) the safety height; outside: hold height.
  // High above the disk the cone is wide and nothing touches: the normal climb limit.
  const double z = aligned ? p_.safety_height_m - 0.1 : in.base.mav.p_world_m[2];
  fly_to(aim, z,
         h > p_.sink_fast_above_m ? planning::OperationMode::kNormal
                                  : planning::OperationMode::kPicking,
         out, aim_velocity);
}

void TreasureHuntMission::lift(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  out.magnet_on = true;
  fly_to({in.base.mav.p_world_m[0], in.base.mav.p_world_m[1]}, p_.exploration_height_m,
         planning::OperationMode::kNormal, out);
  if (in.height_above_ground_m >= p_.lift_check_height_m) {
    attached_yes_ = attached_answers_ = 0;
    enter(State::check_attached, in.base.t_s, out);
  }
}

void TreasureHuntMission::check_attached(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  out.magnet_on = true;
  fly_to({in.base.mav.p_world_m[0], in.base.mav.p_world_m[1]}, p_.exploration_height_m,
         planning::OperationMode::kNormal, out);
  if (in.attached) {
    ++attached_answers_;
    attached_yes_ += *in.attached;
  }
  if (in.base.t_s - entered_s_ < p_.attached_check_s) return;
  if (attached_answers_ > 0 && attached_yes_ >= p_.attached_fraction * attached_answers_) {
    holding_ = true;
    released_ = false;
    last_attached_s_ = in.base.t_s;
    last_attached_p_ = payload_heard_p_ = landing_point(in);
    out.base.events.push_back("picked " + target_colour_ + " #" + std::to_string(*target_id_));
    enter(State::transfer, in.base.t_s, out);
  } else {
    pick_failed(in, out, "not_attached");
  }
}

void TreasureHuntMission::pick_failed(const TreasureHuntInputs& in, TreasureHuntOutputs& out,
                                      const char* why) {
  ++failed_picks_;
  out.magnet_on = false;
  const bool skipped = objects_.failed_pick(*target_id_, in.base.t_s);
  out.base.events.push_back(std::string("pick_failed ") + why + " #" + std::to_string(*target_id_) +
                            (skipped ? " (skipped)" : ""));
  target_id_.reset();
  decide_next(in, out);
  // Climb back to the exploration height whatever comes next.
  if (!out.base.navigation)
    fly_to({in.base.mav.p_world_m[0], in.base.mav.p_world_m[1]}, p_.exploration_height_m,
           planning::OperationMode::kPicking, out);
}

std::array<double, 2> TreasureHuntMission::landing_point(const TreasureHuntInputs& in) const {
  // A falling disk keeps the MAV's horizontal velocity for sqrt(2 h / g) (drag neglected:
  // a 0.5 kg disk at 8 m falls 1.3 s).
  const double fall_s = std::sqrt(2.0 * std::max(0.0, in.height_above_ground_m) / 9.81);
  return {in.base.mav.p_world_m[0] + in.base.mav.v_world_m_s[0] * fall_s,
          in.base.mav.p_world_m[1] + in.base.mav.v_world_m_s[1] * fall_s};
}

bool TreasureHuntMission::disk_fell(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  const std::array<double, 2> landing = landing_point(in);
  if (in.attached && *in.attached) {
    last_attached_s_ = in.base.t_s;
    last_attached_p_ = landing;
  }
  if (in.payload_alive && !in.magnet_timed_out) payload_heard_p_ = landing;
  // The node switched the magnet off by itself (it heard no command: a bus-off): the
  // disk is gone, whatever the camera shows in the next frames.
  const bool not_seen =
      in.attached && !*in.attached && in.base.t_s - last_attached_s_ >= p_.drop_detect_s;
  if (!not_seen && !in.magnet_timed_out) return false;
  out.base.events.push_back(std::string("disk_lost #") + std::to_string(*target_id_) +
                            (in.magnet_timed_out ? " (magnet timed out)" : " (not seen)"));
  // It fell about when it was last known to hang (seen by the camera, or, a timeout,
  // shortly after the node was last heard): it is looked for where it would have landed.
  objects_.dropped(*target_id_, in.magnet_timed_out ? payload_heard_p_ : last_attached_p_,
                   in.base.t_s);
  holding_ = false;
  out.magnet_on = false;
  target_id_.reset();
  decide_next(in, out);
  return true;
}

void TreasureHuntMission::transfer(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  const auto mav = std::array<double, 2>{in.base.mav.p_world_m[0], in.base.mav.p_world_m[1]};
  if (in.drop_zone_occupied) {
    fly_to(p_.wait_point_world_m, p_.transfer_height_m, planning::OperationMode::kNormal, out);
    if (hypot2(mav, p_.wait_point_world_m) < p_.waypoint_radius_m)
      enter(State::wait_in_front, in.base.t_s, out);
    return;
  }
  fly_to(p_.drop_zone_centre_world_m, p_.transfer_height_m, planning::OperationMode::kNormal, out);
  if (inside_drop_zone(mav) && in.base.mav.p_world_m[2] > p_.transfer_height_m - 1.0) {
    box_sightings_ = 0;
    box_search_index_ = 0;
    steady_since_s_ = -1;
    box_servo_.reset(in.base.t_s);
    enter(State::search_drop_box, in.base.t_s, out);
  }
}

void TreasureHuntMission::wait_in_front(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  fly_to(p_.wait_point_world_m, p_.transfer_height_m, planning::OperationMode::kNormal, out);
  if (!in.drop_zone_occupied) {
    enter(State::transfer, in.base.t_s, out);
  } else if (in.base.t_s - entered_s_ > p_.wait_timeout_s) {
    out.base.events.push_back("wait_timeout");
    enter(State::safe_delivery, in.base.t_s, out);
  }
}

bool TreasureHuntMission::steady_for_box(const TreasureHuntInputs& in) const {
  // A box seen while tilting and accelerating carries the attitude's timing error into
  // its position (a degree at 8 m is 14 cm); level and slow, it does not.
  const double speed = std::hypot(in.base.mav.v_world_m_s[0], in.base.mav.v_world_m_s[1]);
  return in.base.tilt_rad < p_.box_max_tilt_rad && speed < p_.box_max_speed_m_s;
}

void TreasureHuntMission::search_drop_box(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  if (in.drop_box_world_m && steady_for_box(in)) {
    // The running mean of the sightings: the box does not move.
    const double k = 1.0 / (++box_sightings_);
    for (int i = 0; i < 2; ++i)
      box_world_m_[i] += k * ((*in.drop_box_world_m)[i] - box_world_m_[i]);
  }
  if (box_sightings_ >= p_.box_confirmations) {
    char found[96];
    std::snprintf(found, sizeof found, "drop_box_found at (%.2f, %.2f)", box_world_m_[0],
                  box_world_m_[1]);
    out.base.events.push_back(found);
    enter(State::drop_over_box, in.base.t_s, out);
    return;
  }
  if (in.base.t_s - entered_s_ > p_.box_search_timeout_s) {
    out.base.events.push_back("drop_box_not_found");
    enter(State::drop_at_centre, in.base.t_s, out);
    return;
  }
  // The zone's centre first (from 8 m the camera sees the whole zone), then a square
  // around it; each point is held level and slow for box_search_dwell_s: only such
  // frames count.
  const double r = p_.box_search_radius_m;
  const std::array<std::array<double, 2>, 5> points{{{0, 0}, {r, r}, {r, -r}, {-r, -r}, {-r, r}}};
  const auto& c = points[box_search_index_ % points.size()];
  const std::array<double, 2> w{p_.drop_zone_centre_world_m[0] + c[0],
                                p_.drop_zone_centre_world_m[1] + c[1]};
  const double t = in.base.t_s;
  if (distance_to(in, w) < p_.waypoint_radius_m && steady_for_box(in)) {
    if (steady_since_s_ < 0) steady_since_s_ = t;
  } else {
    steady_since_s_ = -1;
  }
  if (steady_since_s_ >= 0 && t - steady_since_s_ >= p_.box_search_dwell_s) {
    ++box_search_index_;
    steady_since_s_ = -1;
  }
  fly_to(w, p_.transfer_height_m, planning::OperationMode::kExploration, out);
}

void TreasureHuntMission::advance_descent_servo(const TreasureHuntInputs& in) {
  if (state_ != State::sink || !target_id_) return;
  if (const KnownObject* o = objects_.get(*target_id_))
    servo_.predict(in.base.t_s, {in.base.mav.v_world_m_s[0], in.base.mav.v_world_m_s[1]},
                   o->v_world_m_s);
}

void TreasureHuntMission::note_box(const TreasureHuntInputs& in) {
  if (state_ != State::search_drop_box && state_ != State::drop_over_box) return;
  box_servo_.predict(in.base.t_s, {in.base.mav.v_world_m_s[0], in.base.mav.v_world_m_s[1]}, {0, 0});
  if (in.drop_box_from_body_m && !released_ && steady_for_box(in))
    box_servo_.correct(in.drop_box_stamp_s, *in.drop_box_from_body_m);
}

void TreasureHuntMission::drop_over_box(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  const double height_m = p_.box_rim_height_m + p_.drop_height_above_rim_m;
  if (box_servo_.fresh(in.base.t_s)) {
    // Egocentric (the paper's argument, Sec. 6.2): where the images put the box from
    // the MAV, carried on below the detector's last image by the velocities.
    const auto& p = in.base.mav.p_world_m;
    const auto& offset = box_servo_.offset_m();
    const auto& v_rel = box_servo_.relative_velocity_m_s();
    release_over(in, out, {p[0] + offset[0], p[1] + offset[1]}, height_m,
                 box_servo_.velocity_error_m_s(), std::hypot(v_rel[0], v_rel[1]));
    return;
  }
  // Visual servoing on the field position: the newest detections, not the position found
  // from 8 m, whose GNSS error has moved on since.
  if (in.drop_box_world_m && !released_ && steady_for_box(in))
    for (int i = 0; i < 2; ++i)
      box_world_m_[i] += p_.box_servo_gain * ((*in.drop_box_world_m)[i] - box_world_m_[i]);
  release_over(in, out, box_world_m_, height_m);
}

void TreasureHuntMission::release_over(const TreasureHuntInputs& in, TreasureHuntOutputs& out,
                                       const std::array<double, 2>& p, double release_height_m,
                                       const std::array<double, 2>& v,
                                       std::optional<double> relative_speed) {
  const double t = in.base.t_s;
  // Nothing below to touch: the normal climb limit (1 m/s) down from the 8 m search.
  fly_to(p, release_height_m, planning::OperationMode::kNormal, out, v);
  out.magnet_on = !released_;
  const double speed =
      relative_speed.value_or(std::hypot(in.base.mav.v_world_m_s[0], in.base.mav.v_world_m_s[1]));
  if (!released_ && distance_to(in, p) < p_.drop_align_m && speed < p_.release_max_speed_m_s &&
      std::fabs(in.base.mav.p_world_m[2] - release_height_m) < 0.3) {
    released_ = true;
    released_s_ = t;
    out.magnet_on = false;
    char released[128];
    std::snprintf(released, sizeof released, "released in %s at (%.2f, %.2f) over (%.2f, %.2f)",
                  name(state_), in.base.mav.p_world_m[0], in.base.mav.p_world_m[1], p[0], p[1]);
    out.base.events.push_back(released);
  }
  if (released_ && t - released_s_ >= p_.release_s) {
    ++delivered_;
    objects_.delivered(*target_id_);
    out.base.events.push_back("delivered #" + std::to_string(*target_id_));
    holding_ = false;
    target_id_.reset();
    enter(State::leave_drop_zone, t, out);
  }
}

void TreasureHuntMission::leave_drop_zone(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  fly_to(p_.wait_point_world_m, p_.exploration_height_m, planning::OperationMode::kNormal, out);
  if (!inside_drop_zone({in.base.mav.p_world_m[0], in.base.mav.p_world_m[1]})) {
    released_ = false;
    decide_next(in, out);
  }
}

void TreasureHuntMission::return_home(const TreasureHuntInputs& in, TreasureHuntOutputs& out) {
  out.magnet_on = holding_;
  fly_to(p_.start_zone_centre_world_m, p_.exploration_height_m, planning::OperationMode::kNormal,
         out);
  if (distance_to(in, p_.start_zone_centre_world_m) < p_.home_arrival_radius_m) {
    out.base.request = FcRequest::land;
    enter(State::land_at_home, in.base.t_s, out);
  }
}

TreasureHuntOutputs TreasureHuntMission::step(const TreasureHuntInputs& in) {
  TreasureHuntOutputs out;
  advance_descent_servo(in);
  note_sightings(in);
  note_box(in);
  out.magnet_on = holding_ && !released_;
  if (check_authority(in, out)) return out;
  if (carrying_state() && disk_fell(in, out)) return out;
  const double t = in.base.t_s;
  switch (state_) {
    case State::wait_for_control:
      if (in.base.has_authority) {
        enter(State::take_off, t, out);
      } else {
        out.base.request = FcRequest::obtain_control;
      }
      break;
    case State::take_off:
      take_off(in, out);
      break;
    case State::explore:
      explore(in, out);
      break;
    case State::approach:
      approach(in, out);
      break;
    case State::confirm:
      confirm(in, out);
      break;
    case State::sink:
      sink(in, out);
      break;
    case State::lift:
      lift(in, out);
      break;
    case State::check_attached:
      check_attached(in, out);
      break;
    case State::transfer:
      transfer(in, out);
      break;
    case State::wait_in_front:
      wait_in_front(in, out);
      break;
    case State::search_drop_box:
      search_drop_box(in, out);
      break;
    case State::drop_over_box:
      drop_over_box(in, out);
      break;
    case State::drop_at_centre:
      release_over(in, out, p_.drop_zone_centre_world_m, p_.drop_height_above_rim_m);
      break;
    case State::safe_delivery: {
      // Just inside the border on the side of the waiting point.
      const auto& c = p_.drop_zone_centre_world_m;
      const double dx = p_.wait_point_world_m[0] - c[0], dy = p_.wait_point_world_m[1] - c[1];
      const double inside = p_.drop_zone_half_size_m - p_.safe_delivery_inset_m;
      const double scale = inside / std::max({std::fabs(dx), std::fabs(dy), 1e-9});
      release_over(in, out, {c[0] + dx * scale, c[1] + dy * scale}, p_.drop_height_above_rim_m);
      break;
    }
    case State::leave_drop_zone:
      leave_drop_zone(in, out);
      break;
    case State::return_home:
      return_home(in, out);
      break;
    case State::land_at_home:
      out.magnet_on = holding_;
      if (!airborne(in.base.fc_status) && in.base.fc_status != FcStatus::unknown) {
        out.base.finished = true;
        out.base.outcome = "landed_at_home";
        enter(State::done, t, out);
      }
      break;
    case State::regain_control:
      out.magnet_on = holding_;
      if (in.base.has_authority) {
        out.base.events.push_back("authority_regained");
        enter(resume_state_, t, out);
      } else if (t - control_requested_s_ >= p_.regain_control_interval_s) {
        out.base.request = FcRequest::obtain_control;
        control_requested_s_ = t;
      }
      break;
    case State::done:
      out.base.finished = true;
      break;
  }
  out.base.state = name(state_);
  // What the perception should look for next.
  PerceptionRequest& r = out.perception;
  switch (state_) {
    case State::confirm:
    case State::sink:
      r.mode = PerceptionRequest::Mode::track_colour;
      r.colour = target_colour_;
      if (const KnownObject* o = target_id_ ? objects_.get(*target_id_) : nullptr)
        r.p_world_m = o->predicted(t);
      break;
    case State::lift:
    case State::check_attached:
    case State::transfer:
    case State::wait_in_front:
    case State::safe_delivery:
    case State::drop_at_centre:
      r.mode = PerceptionRequest::Mode::none;
      break;
    case State::search_drop_box:
    case State::drop_over_box:
      r.mode = PerceptionRequest::Mode::drop_box;
      break;
    default:
      r.mode = PerceptionRequest::Mode::all_colours;
  }
  r.attached_check =
      (state_ == State::check_attached || carrying_state()) && !target_colour_.empty();
  if (r.attached_check && r.colour.empty()) r.colour = target_colour_;
  return out;
}

}  // namespace autonomy::missions
