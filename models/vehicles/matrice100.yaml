# DJI Matrice 100 airframe (facts: shared/spec/devices.md).
# Each parameter: value, unit, min, max, description (linted by tests/params).
airframe:
  mass_kg: {value: 2.355, unit: kg, min: 0.5, max: 3.6, description: take-off mass with one TB47D battery (airframe 1755 g + battery 600 g)}
  max_takeoff_mass_kg: {value: 3.6, unit: kg, min: 1.0, max: 5.0, description: maximum take-off mass}
  wheelbase_m: {value: 0.65, unit: m, min: 0.2, max: 2.0, description: diagonal motor-to-motor distance}
  inertia_kg_m2: {value: [0.045, 0.045, 0.07], unit: kg*m^2, description: principal moments Ixx Iyy Izz about the centre of mass in the body frame (x forward, y left, z up); not published (assumed, devices.md range)}
  body_box_m: {value: [0.34, 0.34, 0.12], unit: m, description: collision box of the centre frame and battery (x, y, z extent; assumed)}
  frame_friction_mu: {value: 0.5, unit: '1', min: 0.0, max: 2.0, description: Coulomb friction of the centre frame's collision box (carbon and plastic; assumed)}
  body_drag_area_m2: {value: [0.05, 0.05, 0.14], unit: m^2, description: drag coefficient times area along body x, y, z (quadratic drag; assumed)}
rotors:
  arm_angles_rad: {value: [0.785398, 2.356194, 3.926991, 5.497787], unit: rad, description: direction of each motor arm from body x (X layout; arm length is half the wheelbase)}
  spin_directions: {value: [1, -1, 1, -1], unit: '1', description: +1 when the rotor spins about +z of the body (its reaction torque acts about -z)}
  height_m: {value: 0.05, unit: m, min: -0.5, max: 0.5, description: height of the rotor plane above the centre of mass}
  thrust_coefficient_n_s2: {value: 1.5e-5, unit: N*s^2/rad^2, min: 1.0e-7, max: 1.0e-3, description: thrust k in T = k*omega^2 (hover 5.8 N near 620 rad/s; assumed)}
  torque_coefficient_n_m_s2: {value: 2.1e-7, unit: N*m*s^2/rad^2, min: 1.0e-9, max: 1.0e-4, description: reaction torque q in Q = q*omega^2 (1.4 % of the thrust in metres; assumed, with the efficiency set so hover power is about 250 W)}
  omega_max_rad_s: {value: 950.0, unit: rad/s, min: 100.0, max: 3000.0, description: motor saturation (about 13.5 N per rotor; assumed)}
  omega_idle_rad_s: {value: 160.0, unit: rad/s, min: 0.0, max: 1000.0, description: idle speed once the motors are on}
  motor_time_constant_s: {value: 0.03, unit: s, min: 0.001, max: 0.5, description: first-order lag of rotor speed to its command (DJI 3510 with 1345 propeller; assumed)}
  efficiency: {value: 0.88, unit: '1', min: 0.1, max: 1.0, description: electrical to shaft power (motor and ESC; set so hover lasts about 22 min with a TB47D)}
battery:
  capacity_wh: {value: 99.9, unit: W*h, min: 1.0, max: 1000.0, description: TB47D energy (4500 mAh at 22.2 V)}
  usable_fraction: {value: 0.9, unit: '1', min: 0.1, max: 1.0, description: fraction of the capacity usable before the pack counts as empty}
  voltage_full_v: {value: 25.2, unit: V, min: 1.0, max: 60.0, description: 6S pack voltage at full charge}
  voltage_empty_v: {value: 21.0, unit: V, min: 1.0, max: 60.0, description: 6S pack voltage when the usable energy is spent}
  avionics_power_w: {value: 25.0, unit: W, min: 0.0, max: 500.0, description: constant draw of flight controller, onboard PC and sensors (assumed)}
feet:
  positions_body_m: {value: [0.20, 0.20, -0.26, -0.20, 0.20, -0.26, -0.20, -0.20, -0.26, 0.20, -0.20, -0.26], unit: m, description: centre of each of the four foot pads (x y z per foot) in the body frame (assumed)}
  pad_box_m: {value: [0.06, 0.06, 0.02], unit: m, description: foot pad collision box extent x, y, z (foam rubber)}
  friction_mu: {value: 0.8, unit: '1', min: 0.0, max: 2.0, description: Coulomb friction of the foam rubber pads}
  switch_offsets_foot_m: {value: [0.025, 0.0, -0.025, 0.0], unit: m, description: the two micro switches of each foot (x y per switch), in the pad's bottom face (x, y from its centre)}
  switch_travel_m: {value: 0.0015, unit: m, min: 0.0, max: 0.02, description: a switch closes when a surface is within this distance of its lever on the pad's bottom face}
magnets:
  rated_force_total_n: {value: 860.0, unit: N, min: 0.0, max: 5000.0, description: holding force of all four foot magnets together on steel at zero gap}
  range_m: {value: 0.005, unit: m, min: 0.0001, max: 0.05, description: gap beyond which a magnet exerts no force; the force falls as (1 - gap/range)^2}
flight_controller:
  control_rate_hz: {value: 500.0, unit: Hz, min: 50.0, max: 1000.0, description: rate of the emulated N1 inner loop (a divisor of the physics rate)}
  attitude_time_constant_s: {value: 0.25, unit: s, min: 0.01, max: 2.0, description: identified first-order tilt response to a tilt command (tau 0.25-0.27 s)}
  attitude_gain: {value: 1.0, unit: '1', min: 0.5, max: 1.5, description: static gain of the tilt response (1.1 was identified on a 2.9 kg DJI-interfaced vehicle)}
  attitude_tracking_gain_1_s: {value: 12.0, unit: 1/s, min: 0.1, max: 100.0, description: body rate commanded per radian of attitude error}
  rate_tracking_gain_1_s: {value: 40.0, unit: 1/s, min: 0.1, max: 500.0, description: angular acceleration commanded per rad/s of body rate error}
  tilt_max_rad: {value: 0.6109, unit: rad, min: 0.05, max: 1.0, description: roll and pitch limit (35 deg)}
  climb_rate_max_m_s: {value: 5.0, unit: m/s, min: 0.1, max: 10.0, description: maximum ascent rate}
  descent_rate_max_m_s: {value: 4.0, unit: m/s, min: 0.1, max: 10.0, description: maximum descent rate}
  yaw_rate_max_rad_s: {value: 2.618, unit: rad/s, min: 0.1, max: 6.0, description: yaw rate limit (150 deg/s)}
  yaw_rate_time_constant_s: {value: 0.15, unit: s, min: 0.01, max: 2.0, description: first-order response of the yaw rate to its command}
  yaw_acceleration_max_rad_s2: {value: 3.5, unit: rad/s^2, min: 0.1, max: 50.0, description: the yaw rate reference changes at most this fast (below the rotors' yaw authority, so the loop never winds up)}
  yaw_angle_gain_1_s: {value: 2.0, unit: 1/s, min: 0.1, max: 20.0, description: yaw rate commanded per radian of yaw error in yaw-angle mode}
  horizontal_speed_max_m_s: {value: 17.0, unit: m/s, min: 0.5, max: 30.0, description: speed limit in velocity and position modes (GPS mode)}
  velocity_gain_1_s: {value: 1.8, unit: 1/s, min: 0.05, max: 20.0, description: horizontal acceleration commanded per m/s of velocity error}
  velocity_integral_gain_1_s2: {value: 0.5, unit: 1/s^2, min: 0.0, max: 20.0, description: integral gain of the horizontal velocity loop (holds velocity against steady wind)}
  velocity_integral_limit_m_s2: {value: 3.0, unit: m/s^2, min: 0.0, max: 10.0, description: bound of the velocity integrator's acceleration}
  position_gain_1_s: {value: 1.0, unit: 1/s, min: 0.05, max: 20.0, description: horizontal velocity commanded per metre of position error}
  climb_gain_1_s: {value: 4.0, unit: 1/s, min: 0.1, max: 50.0, description: vertical acceleration commanded per m/s of climb rate error}
  climb_integral_gain_1_s2: {value: 2.0, unit: 1/s^2, min: 0.0, max: 50.0, description: integral gain of the climb rate loop (absorbs payload and battery sag)}
  climb_integral_band_m_s: {value: 0.5, unit: m/s, min: 0.0, max: 5.0, description: the climb integrator runs only while the climb rate error is within this band (anti-windup)}
  climb_integral_limit_m_s2: {value: 4.9, unit: m/s^2, min: 0.0, max: 10.0, description: bound of the climb integrator's acceleration (covers payloads up to the maximum take-off mass)}
  height_gain_1_s: {value: 1.0, unit: 1/s, min: 0.05, max: 20.0, description: climb rate commanded per metre of height error}
  setpoint_timeout_s: {value: 0.5, unit: s, min: 0.02, max: 10.0, description: without a new setpoint for this long in the air the N1 hovers (failsafe)}
  takeoff_height_m: {value: 1.2, unit: m, min: 0.3, max: 10.0, description: automatic take-off climbs to this height above home}
  takeoff_climb_rate_m_s: {value: 1.5, unit: m/s, min: 0.1, max: 5.0, description: climb rate of the automatic take-off}
  landing_descent_rate_m_s: {value: 0.8, unit: m/s, min: 0.1, max: 4.0, description: descent rate of the automatic landing}
  touchdown_speed_m_s: {value: 0.15, unit: m/s, min: 0.01, max: 1.0, description: landing counts as touched down when descending slower than this while commanding descent}
  touchdown_time_s: {value: 0.5, unit: s, min: 0.05, max: 5.0, description: for this long}
  ground_detect_descent_m_s: {value: 1.0, unit: m/s, min: 0.1, max: 5.0, description: "under SDK control, a commanded descent at least this fast that does not descend (slower than touchdown_speed_m_s) for ground_detect_time_s is a landing: the N1 spins the motors down as after its landing task (assumed; the stick-down motor stop of DJI flight controllers)"}
  ground_detect_speed_m_s: {value: 0.4, unit: m/s, min: 0.01, max: 2.0, description: "the SDK ground detection's 'not descending': the N1's estimated descent slower than this (wider than touchdown_speed_m_s because its own velocity estimate errs by about 0.1 m/s, 0.2 at 2 sigma; assumed)"}
  ground_detect_time_s: {value: 1.0, unit: s, min: 0.1, max: 10.0, description: see ground_detect_descent_m_s}
  finishing_landing_time_s: {value: 1.0, unit: s, min: 0.1, max: 10.0, description: time spent spinning down after touchdown before the motors stop}
  go_home_height_m: {value: 10.0, unit: m, min: 1.0, max: 100.0, description: go-home climbs to at least this height above home before flying back}
  go_home_speed_m_s: {value: 6.0, unit: m/s, min: 0.5, max: 17.0, description: horizontal speed of go-home}
  go_home_arrival_radius_m: {value: 0.5, unit: m, min: 0.05, max: 10.0, description: go-home starts landing within this horizontal distance of home}
  task_height_tolerance_m: {value: 0.06, unit: m, min: 0.01, max: 2.0, description: take-off and the go-home climb end within this distance of their target height}
  min_thrust_tilt_cos: {value: 0.5, unit: '1', min: 0.1, max: 1.0, description: the thrust's tilt compensation 1/cos(tilt) uses at least this cosine (no thrust runaway when inverted)}
  in_air_height_m: {value: 0.3, unit: m, min: 0.01, max: 5.0, description: above this height over home a climbing vehicle counts as in the air}
