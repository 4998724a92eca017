# Challenge 1 landing in wind: a steady 5 m/s wind from the west-south-west
# plus gusts (Gauss-Markov, 2 m/s horizontal, 3 s correlation), as the paper's
# competition days had strong steady wind with gusts up to about 9 m/s. Same
# world, vehicle and seed as c1_landing.
name: c1_landing_wind
description: Challenge 1 landing on the vehicle moving at 15 km/h in steady wind with gusts
arena: mbzirc2017
seed: 1
clock: lockstep
time_limit_s: {value: 60, unit: s, min: 1, max: 1200, description: the run ends as a timeout after this much simulated time}
control_period_s: {value: 0.02, unit: s, min: 0.005, max: 0.1, description: lockstep period (the autonomy's 50 Hz control step)}
reply_timeout_s: {value: 1.0, unit: s, min: 0.01, max: 30, description: lockstep wait for each autonomy's reply per period (wall clock) before a missed deadline is counted}
wind:
  steady_world_m_s: {value: [4.6, 1.9, 0.0], unit: m/s, description: steady wind in the field frame (5 m/s towards the east-north-east)}
  gust_std_m_s: {value: 2.0, unit: m/s, min: 0.0, max: 10.0, description: standard deviation of the horizontal gusts (peaks near 9 m/s with the steady wind)}
  gust_correlation_time_s: {value: 3.0, unit: s, min: 0.1, max: 600.0, description: correlation time of the gusts}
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
