# expect: arena: expected an arena in
name: c1_landing
description: Challenge 1 landing on the vehicle moving at 15 km/h (random start position)
arena: atlantis
seed: 1
clock: lockstep
time_limit_s: {value: 60, unit: s, min: 1, max: 1200, description: the run ends as a timeout after this much simulated time}
control_period_s: {value: 0.02, unit: s, min: 0.005, max: 0.1, description: lockstep period (the autonomy's 50 Hz control step)}
late_threshold_s: {value: 0.025, unit: s, min: 0.0, max: 10, description: "realtime and scaled clocks: a rig further behind the wall clock than this skips camera exposures instead of slowing the world down (about one 40 Hz frame)"}
reply_timeout_s: {value: 1.0, unit: s, min: 0.01, max: 30, description: lockstep wait for each autonomy's reply per period (wall clock) before a missed deadline is counted}
landing_vehicle: {enabled: true}
vehicles:
  - id: mav1
    model: matrice100
    role: landing
    start_p_world_m: [-35.0, -22.0, 0.0]
    start_yaw_rad: 0.0
    flight_controller:
      app_id: 1022384
      app_key: 8bd0c6d1e4bde9be7d0bd3d85a3bbaf2b71ae27f71ea9f0c3a10a4ec7e8f6c35
      rc_mode: f
    mission: landing
