# The Challenge 1 landing mission (paper Fig. 9, Sec. 6.1; shared/spec/mbzirc2017.md).
landing_mission:
  search_point_world_m: {value: [0.0, 0.0], unit: m, description: search point in the field frame (the field centre)}
  search_height_m: {value: 8.0, unit: m, min: 2.0, max: 19.0, description: search altitude (paper 8 m; below the 20 m safety ceiling)}
  takeoff_height_m: {value: 1.2, unit: m, min: 0.3, max: 5.0, description: "the take-off climbs vertically to this own height before flying to the search point (the N1's own take-off task goes to 1.2 m)"}
  takeoff_climb_rate_m_s: {value: 1.5, unit: m/s, min: 0.1, max: 5.0, description: climb rate commanded during the take-off (the N1's take-off task climbs at 1.5 m/s)}
  takeoff_abort_tilt_rad: {value: 0.35, unit: rad, min: 0.05, max: 1.5, description: "a tilt beyond this during the take-off (20 deg; a level take-off stays within a few degrees) means a dead motor or ESC: the motors are stopped while the MAV is still on the ground (assumed)"}
  takeoff_retry_s: {value: 1.0, unit: s, min: 0.1, max: 10.0, description: "motors-on is asked again when the MAV is still on the ground this long after asking (a lost ACK)"}
  search_yaw_rate_rad_s: {value: 0.6283, unit: rad/s, min: 0.0, max: 2.0, description: rotation while flying to and at the search point (0.1 Hz)}
  search_arrival_radius_m: {value: 1.0, unit: m, min: 0.1, max: 10.0, description: the search point counts as reached within this distance}
  search_timeout_s: {value: 0.0, unit: s, min: 0.0, max: 3600.0, description: fly home and land after searching this long without a detection (0 never)}
  rotate_yaw_tolerance_rad: {value: 0.349, unit: rad, min: 0.01, max: 3.14, description: approach begins once the front camera points within this of the pattern (20 deg)}
  yaw_along_flight_distance_m: {value: 5.0, unit: m, min: 0.0, max: 50.0, description: closer than this the MAV yaws along the flight direction}
  min_speed_for_heading_m_s: {value: 0.5, unit: m/s, min: 0.0, max: 5.0, description: "below this the target filter's velocity gives no direction of travel: the MAV keeps its yaw close in and the landing decision skips the heading check (assumed)"}
  glide_slope: {value: 0.5, unit: m/m, min: 0.05, max: 5.0, description: desired height above the pattern per metre of horizontal distance (glide path; assumed)}
  approach_min_height_m: {value: 1.0, unit: m, min: 0.2, max: 5.0, description: the glide path does not go lower than this above the pattern before the landing decision (assumed)}
  descent_cone_half_angle_rad: {value: 1.047, unit: rad, min: 0.1, max: 1.5, description: no active descent while the pattern is outside this downward cone (60 deg)}
  decision_distance_m: {value: 0.35, unit: m, min: 0.05, max: 2.0, description: landing decision needs the horizontal offset to the pattern below this (assumed)}
  decision_height_m: {value: 1.3, unit: m, min: 0.2, max: 5.0, description: landing decision needs the height above the pattern below this (assumed)}
  decision_relative_speed_m_s: {value: 0.6, unit: m/s, min: 0.05, max: 5.0, description: landing decision needs the speed relative to the pattern below this (assumed)}
  decision_yaw_error_rad: {value: 0.35, unit: rad, min: 0.01, max: 3.15, description: "landing decision needs the heading within this of the vehicle's direction of travel (relative orientation, paper Sec. 6.1; 20 deg assumed)"}
  final_descent_depth_m: {value: 0.4, unit: m, min: 0.0, max: 2.0, description: the final descent aims this far below the pattern (paper 40 cm)}
  final_descent_max_offset_m: {value: 0.9, unit: m, min: 0.1, max: 5.0, description: "the final descent goes on only while the horizontal offset to the pattern estimate is below this; beyond, the feet would miss the 1.5 m platform (half diagonal 1.06 m), so the MAV goes back to the approach, which climbs to the glide path and decides again (assumed; campaign c1_landing_200 seed 7 descended 3 m beside the vehicle in a curve)"}
  lost_timeout_s: {value: 1.0, unit: s, min: 0.05, max: 30.0, description: abort to the search point when the pattern was not seen for longer than this (assumed)}
  final_descent_blind_height_m: {value: 0.5, unit: m, min: 0.0, max: 3.0, description: "in the final descent, closer than this above the pattern (own height estimate) a lost pattern does not abort at once: the bottom camera is too close to see it (assumed)"}
  final_descent_blind_s: {value: 1.5, unit: s, min: 0.0, max: 10.0, description: "how long beyond lost_timeout_s the final descent goes on blind, on the filter's prediction, before it aborts (assumed; the vehicle's 20 m curve leaves a constant-velocity prediction 0.4 m off after 1 s)"}
  touchdown_press_rate_m_s: {value: 2.0, unit: m/s, min: 0.1, max: 10.0, description: "after touchdown the MAV commands this descent until the rotors are off, so it cannot lift off again (paper: the setpoint is set to a large negative value); the flight controller detects the landing and stops the rotors"}
  touchdown_switches: {value: 2, unit: count, min: 1, max: 8, description: closed foot switches (not suspect) that mean touchdown when the rest agrees}
  touchdown_height_tolerance_m: {value: 0.6, unit: m, min: 0.05, max: 3.0, description: "a touchdown needs the own (visually corrected) height within this of the pattern's: the feet on the platform, not on the ground 1.1-1.5 m below it beside the vehicle (assumed; the barometer drifts about 1 m per flight, the visual correction keeps its error to a few decimetres)"}
  touchdown_max_offset_m: {value: 1.0, unit: m, min: 0.1, max: 5.0, description: "a touchdown needs the horizontal offset to the pattern estimate below this (the 1.5 m platform's half diagonal, about 1.06 m; assumed)"}
  touchdown_contact_loss_s: {value: 0.3, unit: s, min: 0.02, max: 10.0, description: "after touchdown, while the rotors still turn, trusted switches open for this long (the MAV slid off the platform's edge) make it climb away instead of pressing on (assumed; longer than a bounce)"}
  touchdown_tip_tilt_rad: {value: 0.35, unit: rad, min: 0.05, max: 1.5, description: "after touchdown, while the rotors still turn, a tilt beyond this (20 deg: feet on the platform's edge, the MAV tipping over it) makes it climb away instead of pressing on (assumed)"}
  suspect_switch_height_m: {value: 1.0, unit: m, min: 0.2, max: 20.0, description: "a foot switch closed while the MAV is this high above the ground and the pattern is suspect for the rest of the flight and no longer counts (a stuck switch, a loose wire; assumed)"}
  home_arrival_radius_m: {value: 1.0, unit: m, min: 0.1, max: 10.0, description: home counts as reached within this distance}
  decision_min_gps_health: {value: 1, unit: count, min: 0, max: 5, description: "no landing decision while the N1's GPS health is below this (0: no fix; the N1 dead-reckons then and its velocity, which the interception uses, degrades; assumed)"}
  regain_control_interval_s: {value: 1.0, unit: s, min: 0.02, max: 60.0, description: "with control authority lost in flight (compass failsafe, pilot's switch) the mission asks for it again this often while the N1 holds (assumed)"}
