#include "autonomy/missions/landing_mission.hpp"

namespace autonomy::missions {

LandingMissionParams LandingMissionParams::load(
    const firmware_bridge::params::ParameterNode& root) {
  const auto m = root.child("landing_mission");
  LandingMissionParams p;
  const auto search = m.numbers("search_point_world_m", 2);
  p.search_point_world_m = {search[0], search[1]};
  p.search_height_m = m.number("search_height_m");
  p.takeoff_height_m = m.number("takeoff_height_m", 0.3, 5.0);
  p.takeoff_climb_rate_m_s = m.number("takeoff_climb_rate_m_s", 0.1, 5.0);
  p.takeoff_abort_tilt_rad = m.number("takeoff_abort_tilt_rad", 0.05, 1.5);
  p.takeoff_retry_s = m.number("takeoff_retry_s", 0.1, 10.0);
  p.search_yaw_rate_rad_s = m.number("search_yaw_rate_rad_s");
  p.search_arrival_radius_m = m.number("search_arrival_radius_m");
  p.search_timeout_s = m.number("search_timeout_s");
  p.rotate_yaw_tolerance_rad = m.number("rotate_yaw_tolerance_rad");
  p.yaw_along_flight_distance_m = m.number("yaw_along_flight_distance_m");
  p.min_speed_for_heading_m_s = m.number("min_speed_for_heading_m_s");
  p.glide_slope = m.number("glide_slope");
  p.approach_min_height_m = m.number("approach_min_height_m");
  p.descent_cone_half_angle_rad = m.number("descent_cone_half_angle_rad");
  p.decision_distance_m = m.number("decision_distance_m");
  p.decision_height_m = m.number("decision_height_m");
  p.decision_relative_speed_m_s = m.number("decision_relative_speed_m_s");
  p.decision_yaw_error_rad = m.number("decision_yaw_error_rad");
  p.final_descent_depth_m = m.number("final_descent_depth_m");
  p.final_descent_max_offset_m = m.number("final_descent_max_offset_m", 0.1, 5.0);
  p.lost_timeout_s = m.number("lost_timeout_s");
  p.final_descent_blind_height_m = m.number("final_descent_blind_height_m");
  p.final_descent_blind_s = m.number("final_descent_blind_s");
  p.touchdown_switches = static_cast<int>(m.integer("touchdown_switches", 1, 8));
  p.touchdown_height_tolerance_m = m.number("touchdown_height_tolerance_m", 0.05, 3.0);
  p.touchdown_max_offset_m = m.number("touchdown_max_offset_m", 0.1, 5.0);
  p.suspect_switch_height_m = m.number("suspect_switch_height_m", 0.2, 20.0);
  p.touchdown_contact_loss_s = m.number("touchdown_contact_loss_s", 0.02, 10.0);
  p.touchdown_tip_tilt_rad = m.number("touchdown_tip_tilt_rad", 0.05, 1.5);
  p.touchdown_press_rate_m_s = m.number("touchdown_press_rate_m_s", 0.1, 10.0);
  p.home_arrival_radius_m = m.number("home_arrival_radius_m");
  p.decision_min_gps_health = static_cast<int>(m.integer("decision_min_gps_health", 0, 5));
  p.regain_control_interval_s = m.number("regain_control_interval_s", 0.02, 60.0);
  return p;
}

LandingMissionParams LandingMissionParams::load_file(const std::filesystem::path& path) {
  return load(firmware_bridge::params::ParameterNode::load_file(path));
}

}  // namespace autonomy::missions
