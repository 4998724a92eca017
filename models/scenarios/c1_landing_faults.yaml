# Challenge 1 landing with realistic sensors and a few of the faults the team
# met (docs/faults.md): the N1 broadcasts its estimate (GNSS error, barometric
# height with drift), the barometer drifts during the search, GNSS jumps once
# the MAV is above 6 m, the FC line loses and delays bytes for a while, one
# foot switch sticks closed in flight (touchdown needs two), and a side gust
# hits during the search. Same world, vehicle, seed, base station and breeze
# as c1_landing: the difference between the two is the faults.
name: c1_landing_faults
description: Challenge 1 landing with realistic sensors and scheduled faults
arena: mbzirc2017
seed: 1
clock: lockstep
time_limit_s: {value: 60, unit: s, min: 1, max: 1200, description: the run ends as a timeout after this much simulated time}
control_period_s: {value: 0.02, unit: s, min: 0.005, max: 0.1, description: lockstep period (the autonomy's 50 Hz control step)}
reply_timeout_s: {value: 0.25, unit: s, min: 0.01, max: 30, description: lockstep wait for each autonomy's reply per period (wall clock) before a missed deadline is counted; shorter than c1_landing's because a late or lost closing broadcast (serial latency and loss below) makes the autonomy skip a period and the rig wait this long for it}
sensors: realistic
basestation: true
radio:
  latency_s: {value: 0.05, unit: s, min: 0.0, max: 10.0, description: one-way radio latency (WiFi under load; three 20 ms periods)}
  loss_probability: {value: 0.0, unit: '1', min: 0.0, max: 1.0, description: "datagram loss on every link; 0 here because the rig scores mission events (first_detection) from the downlink, which sends each event once; the corrections ride out loss through the autonomy's 3 s stale timeout"}
wind:
  steady_world_m_s: {value: [2.3, 0.9, 0.0], unit: m/s, description: "a light breeze (2.5 m/s, Beaufort 2) towards the east-north-east, as c1_landing_wind's direction"}
  gust_std_m_s: {value: 0.7, unit: m/s, min: 0.0, max: 10.0, description: standard deviation of the horizontal gusts}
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
faults:
  # 0.02 m/s for 40 s: 0.8 m of extra barometric drift (the paper saw about 1 m per flight).
  - {device: mav1/baro, kind: baro_drift_ramp, at_s: 5, duration_s: 40, rate_m_s: 0.02}
  # A 3.6 m jump of the MAV's GNSS solution for 10 s, once it is above 6 m.
  - {device: mav1/gnss, kind: gnss_jump, when: {height_above_m: 6}, duration_s: 10, offset_ned_m: [3, -2, 0]}
  # 0.1 % of the bytes to the autonomy lost for 5 s: about one broadcast in seven.
  - {device: mav1/fc, kind: serial_byte_loss, at_s: 20, duration_s: 5, probability: 0.001, direction: to_driver}
  # 30 ms extra latency on the FC line for 5 s.
  - {device: mav1/fc, kind: serial_latency, at_s: 40, duration_s: 5, latency_s: 0.03}
  # Switch 5 stuck closed from 3 m up, to the end: one closed switch in the air.
  - {device: mav1/feet, kind: foot_switch_stuck, when: {height_above_m: 3}, switches: [5], state: closed}
  # A 5 m/s gust from the side, rising over 2 s, for 8 s.
  - {device: world/wind, kind: wind_gust, at_s: 30, duration_s: 8, gust_world_m_s: [0, 5, 0], rise_time_s: 2}
