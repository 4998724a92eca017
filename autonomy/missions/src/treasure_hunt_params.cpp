#include <cmath>

#include "autonomy/missions/treasure_hunt_mission.hpp"

namespace autonomy::missions {

namespace {
std::array<double, 2> point(const firmware_bridge::params::ParameterNode& n, const char* key) {
  const auto v = n.numbers(key, 2);
  return {v[0], v[1]};
}
}  // namespace

TreasureHuntParams TreasureHuntParams::load(const firmware_bridge::params::ParameterNode& root) {
  TreasureHuntParams p;
  const auto a = root.child("arena");
  p.sector.min_world_m = point(a, "sector_min_world_m");
  p.sector.max_world_m = point(a, "sector_max_world_m");
  if (!(p.sector.min_world_m[0] < p.sector.max_world_m[0] &&
        p.sector.min_world_m[1] < p.sector.max_world_m[1]))
    throw firmware_bridge::params::ParameterError(a.where() +
                                                  ": sector_min_world_m must lie below and left "
                                                  "of sector_max_world_m");
  p.drop_zone_centre_world_m = point(a, "drop_zone_centre_world_m");
  p.drop_zone_half_size_m = a.number("drop_zone_half_size_m");
  p.wait_point_world_m = point(a, "wait_point_world_m");
  p.start_zone_centre_world_m = point(a, "start_zone_centre_world_m");

  const auto f = root.child("flight");
  p.takeoff_height_m = f.number("takeoff_height_m");
  p.takeoff_climb_rate_m_s = f.number("takeoff_climb_rate_m_s");
  p.takeoff_abort_tilt_rad = f.number("takeoff_abort_tilt_deg") * M_PI / 180.0;
  p.takeoff_retry_s = f.number("takeoff_retry_s");
  p.exploration_height_m = f.number("exploration_height_m");
  p.lane_spacing_m = f.number("lane_spacing_m");
  p.border_margin_m = f.number("border_margin_m");
  p.waypoint_radius_m = f.number("waypoint_radius_m");
  p.exploration_seed = static_cast<std::uint64_t>(f.integer("exploration_seed", 0, 1LL << 62));
  p.max_exploration_rounds = static_cast<int>(f.integer("max_exploration_rounds", 1, 1000));
  p.regain_control_interval_s = f.number("regain_control_interval_s");
  p.return_battery_fraction = f.number("return_battery_fraction");
  p.home_arrival_radius_m = f.number("home_arrival_radius_m");

  const auto k = root.child("picking");
  p.confirm_radius_m = k.number("confirm_radius_m");
  p.confirm_max_speed_m_s = k.number("confirm_max_speed_m_s");
  p.confirm_timeout_s = k.number("confirm_timeout_s");
  p.sink_r2_m = k.number("cone_r2_m");
  p.sink_h2_m = k.number("cone_h2_m");
  p.sink_h1_m = k.number("cone_h1_m", 0.0, p.sink_h2_m - 0.01);
  p.disk_radius_m = k.number("disk_radius_m");
  p.sink_r1_fraction = k.number("cone_r1_fraction");
  p.sink_timeout_s = k.number("sink_timeout_s");
  p.sink_fast_above_m = k.number("sink_fast_above_m");
  p.sink_max_speed_m_s = k.number("sink_max_speed_m_s");
  p.lost_timeout_s = k.number("lost_timeout_s");
  p.reacquire_after_s = k.number("reacquire_after_s");
  p.servo.max_image_age_s = k.number("servo_max_age_s");
  p.servo.position_gain = k.number("servo_position_gain", 0.0, 1.0);
  p.servo.bias_gain_1_s = k.number("servo_bias_gain_1_s");
  p.servo.max_bias_m_s = k.number("servo_max_bias_m_s");
  p.reacquire_height_m = k.number("reacquire_height_m");
  p.magnet_depth_m = k.number("magnet_depth_m");
  p.disk_top_m = k.number("disk_top_m");
  p.safety_height_m = k.number("safety_height_m");
  p.lift_check_height_m = k.number("lift_check_height_m");
  p.attached_check_s = k.number("attached_check_s");
  p.attached_fraction = k.number("attached_fraction");
  p.drop_detect_s = k.number("drop_detect_s");

  const auto d = root.child("delivery");
  p.box_servo = p.servo;
  p.box_servo.max_image_age_s = d.number("box_servo_max_age_s");
  p.transfer_height_m = d.number("transfer_height_m");
  p.box_search_radius_m = d.number("box_search_radius_m");
  p.box_search_timeout_s = d.number("box_search_timeout_s");
  p.box_search_dwell_s = d.number("box_search_dwell_s");
  p.box_confirmations = static_cast<int>(d.integer("box_confirmations", 1, 1000));
  p.drop_height_above_rim_m = d.number("drop_height_above_rim_m");
  p.box_rim_height_m = d.number("box_rim_height_m");
  p.drop_align_m = d.number("drop_align_m");
  p.release_s = d.number("release_s");
  p.release_max_speed_m_s = d.number("release_max_speed_m_s");
  p.box_servo_gain = d.number("box_servo_gain");
  p.box_max_tilt_rad = d.number("box_max_tilt_deg") * M_PI / 180.0;
  p.box_max_speed_m_s = d.number("box_max_speed_m_s");
  p.wait_timeout_s = d.number("wait_timeout_s");
  p.drop_zone_ignore_margin_m = d.number("drop_zone_ignore_margin_m");
  p.safe_delivery_inset_m = d.number("safe_delivery_inset_m", 0.0, p.drop_zone_half_size_m);

  const auto o = root.child("objects");
  p.objects.association_radius_m = o.number("association_radius_m");
  p.objects.max_object_speed_m_s = o.number("max_object_speed_m_s");
  p.objects.association_growth_s = o.number("association_growth_s");
  p.objects.velocity_window_s = o.number("velocity_window_s");
  p.objects.moving_speed_m_s = o.number("moving_speed_m_s");
  p.objects.stale_after_s = o.number("stale_after_s");
  p.objects.max_attempts = static_cast<int>(o.integer("max_attempts", 1, 100));
  p.objects.retry_skipped_after_s = o.number("retry_skipped_after_s");
  return p;
}

TreasureHuntParams TreasureHuntParams::load_file(const std::filesystem::path& path) {
  return load(firmware_bridge::params::ParameterNode::load_file(path));
}

}  // namespace autonomy::missions
