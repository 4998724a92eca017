# Challenge 1 landing with realistic sensors and the base station: the N1
# broadcasts its GNSS-error-laden estimate; the base station's receiver, on a
# pty at its surveyed position, shares the arena's atmospheric error; the
# basestation program broadcasts the correction offset at 1 Hz through the
# rig's radio relay and the autonomy subtracts it. Same world, vehicle and seed
# as c1_landing.
name: c1_landing_basestation
description: Challenge 1 landing with realistic sensors and GNSS corrections from the base station
arena: mbzirc2017
seed: 1
clock: lockstep
time_limit_s: {value: 60, unit: s, min: 1, max: 1200, description: the run ends as a timeout after this much simulated time}
control_period_s: {value: 0.02, unit: s, min: 0.005, max: 0.1, description: lockstep period (the autonomy's 50 Hz control step)}
reply_timeout_s: {value: 1.0, unit: s, min: 0.01, max: 30, description: lockstep wait for each autonomy's reply per period (wall clock) before a missed deadline is counted}
sensors: realistic
basestation: true
radio:
  latency_s: {value: 0.05, unit: s, min: 0.0, max: 10.0, description: one-way radio latency (WiFi under load; three 20 ms periods)}
  loss_probability: {value: 0.0, unit: '1', min: 0.0, max: 1.0, description: "datagram loss on every link; 0 here because the rig scores mission events (first_detection) from the downlink, which sends each event once (a 2 % loss lost it in a trial run); the corrections ride out loss through the autonomy's 3 s stale timeout"}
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
