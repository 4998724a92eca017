#include "autonomy/app/treasure_hunt_runner.hpp"

#include <cstdio>

namespace autonomy::app {

TreasureHuntRunner::TreasureHuntRunner(missions::TreasureHuntParams mission,
                                       estimation::LaserHeightParams laser,
                                       std::unique_ptr<ObjectTracker> objects,
                                       double body_height_on_feet_m)
    : mission_(mission),
      laser_(laser),
      objects_(std::move(objects)),
      body_height_on_feet_m_(body_height_on_feet_m) {}

void TreasureHuntRunner::update_height(const FcState& s, const TreasureHuntStepInputs& in) {
  // The statuses carrying a new LIDAR sample (the node repeats the last range between).
  for (const firmware_bridge::payload::Status& st : in.statuses) {
    if (!st.lidar_fresh) continue;
    estimation::LaserRange m;
    m.stamp_s = s.t_s;  // within one control period of the sample
    m.range_m = st.lidar_distance_cm / 100.0;
    m.valid_return = st.lidar_status == firmware_bridge::payload::LidarStatus::kOk;
    m.baro_height_m = s.mav.p_world_m[2];
    m.q_body_to_ned_wxyz = {in.q_ned_frd.w(), in.q_ned_frd.x(), in.q_ned_frd.y(), in.q_ned_frd.z()};
    m.commanded_climb_m_s = in.commanded_climb_m_s;
    laser_.update(m);
  }
}

missions::TreasureHuntOutputs TreasureHuntRunner::step(FcState& s,
                                                       const TreasureHuntStepInputs& in) {
  update_height(s, in);
  // Until the laser has an offset, the barometer zeroed on the feet.
  const double offset_m = laser_.valid() ? laser_.offset_m() : body_height_on_feet_m_;
  const ObjectTrackerStep seen = objects_->step(s.t_s, offset_m);
  s.mav.p_world_m[2] += offset_m;

  missions::TreasureHuntInputs hunt;
  hunt.base.t_s = s.t_s;
  hunt.base.mav = s.mav;
  hunt.base.fc_status = s.status;
  hunt.base.has_authority = in.has_authority;
  hunt.base.gps_health = s.gps_health;
  hunt.base.tilt_rad =
      std::acos(std::clamp(std::cos(s.roll_rad) * std::cos(s.pitch_rad), -1.0, 1.0));
  hunt.height_above_ground_m = s.mav.p_world_m[2];
  hunt.objects = seen.objects;
  hunt.attached = seen.attached;
  hunt.drop_box_world_m = seen.drop_box_world_m;
  hunt.drop_box_from_body_m = seen.drop_box_from_body_m;
  hunt.drop_box_stamp_s = seen.drop_box_stamp_s;
  hunt.rod_switch_closed = in.payload && in.payload->rod_switch_closed;
  hunt.payload_alive = in.payload_alive;
  for (const firmware_bridge::payload::Status& st : in.statuses)
    hunt.magnet_timed_out = hunt.magnet_timed_out || st.command_timeout;
  hunt.battery_fraction = in.battery_fraction;
  missions::TreasureHuntOutputs out = mission_.step(hunt);
  // From the contact to the release a disk may hang in reach of the LIDAR's beam.
  laser_.set_payload_hanging(mission_.disk_may_hang());
  objects_->set_request(out.perception);
  return out;
}

std::string TreasureHuntRunner::summary() const {
  char line[192];
  std::snprintf(line, sizeof line,
                "treasure hunt: delivered %d, failed picks %d; laser height %s, offset %+.2f m, "
                "rejected %ld; ",
                mission_.delivered(), mission_.failed_picks(), laser_.valid() ? "on" : "not yet",
                laser_.offset_m(), laser_.rejected());
  return line + objects_->summary();
}

}  // namespace autonomy::app
