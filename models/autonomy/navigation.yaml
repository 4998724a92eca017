# Navigation: the time-optimal trajectory generator used as an MPC
# (paper Sec. 5, Table 4; shared/spec/mbzirc2017.md). Loaded by
# autonomy::planning::MpcParameters. Values marked (assumed) are not in the paper.
mpc:
  period_s: {value: 0.02, unit: s, min: 0.005, max: 0.2, description: replanning period of the closed loop (50 Hz)}
  dt_setp_xy_s: {value: 0.25, unit: s, min: 0.0, max: 2.0, description: lookahead at which the horizontal acceleration setpoint is sampled from the plan (Table 4 says 0.15 s; against the identified 0.25 s attitude lag of the N1 that oscillates in closed loop, see docs/planning.md)}
  dt_setp_z_s: {value: 0.5, unit: s, min: 0.0, max: 2.0, description: lookahead at which the climb-rate setpoint is sampled from the plan (Table 4)}
  gravity_m_s2: {value: 9.81, unit: m/s^2, min: 9.7, max: 9.9, description: gravity in theta = atan2(a_x, g) and phi = atan2(a_y, g)}
  yaw_gain_1_s: {value: 1.5, unit: 1/s, min: 0.0, max: 20.0, description: proportional yaw gain K_p of yaw_rate = K_p (yaw_setp - yaw) (assumed)}
  yaw_rate_max_rad_s: {value: 1.75, unit: rad/s, min: 0.1, max: 5.0, description: clamp of the yaw-rate command (assumed; about 100 deg/s)}
  alpha_min_distance_m: {value: 0.3, unit: m, min: 0.0, max: 10.0, description: below this horizontal distance to the target the frame rotation alpha is kept from the last step (assumed)}
limits:
  a_max_xy_m_s2: {value: 4.73, unit: m/s^2, min: 0.1, max: 20.0, description: horizontal acceleration limit per MPC axis, all modes (Table 4)}
  a_max_z_m_s2: {value: 10.0, unit: m/s^2, min: 0.1, max: 30.0, description: vertical acceleration limit, all modes (Table 4)}
  j_max_xy_m_s3: {value: 5.0, unit: m/s^3, min: 0.1, max: 200.0, description: horizontal jerk limit, all modes (Table 4)}
  j_max_z_m_s3: {value: 50.0, unit: m/s^3, min: 0.1, max: 500.0, description: vertical jerk limit, all modes (Table 4)}
modes:
  normal:
    v_max_xy_m_s: {value: 8.33, unit: m/s, min: 0.1, max: 8.34, description: horizontal velocity limit per MPC axis (Table 4; 30 km/h is the MBZIRC maximum)}
    v_max_z_m_s: {value: 1.0, unit: m/s, min: 0.1, max: 5.0, description: vertical velocity limit (Table 4)}
  exploration:
    v_max_xy_m_s: {value: 6.0, unit: m/s, min: 0.1, max: 8.34, description: horizontal velocity limit during exploration (Table 4)}
    v_max_z_m_s: {value: 1.0, unit: m/s, min: 0.1, max: 5.0, description: vertical velocity limit during exploration (Table 4)}
  picking:
    v_max_xy_m_s: {value: 8.33, unit: m/s, min: 0.1, max: 8.34, description: horizontal velocity limit during picking (Table 4)}
    v_max_z_m_s: {value: 0.5, unit: m/s, min: 0.05, max: 5.0, description: vertical velocity limit during picking (Table 4)}
