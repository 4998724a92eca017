# MBZIRC 2017 Challenge 3, the treasure hunt, with one picking MAV (paper Sec. 6.2
# and 8; issue 18): one of the six seeded arenas of models/arenas/c3_treasure_hunt.yaml
# (--seed s picks layout ((s - 1) mod 6) + 1): 13 static disks, 3 yellow disks on
# moving bases, orange objects, coloured paint on the sand, the start zone and the
# drop zone with its box. Realistic sensors as in c1_landing_basestation: the N1's
# GNSS-error-laden estimate with the base station's corrections over the radio,
# barometer drift (models/sensors/barometer.yaml), the LIDAR-Lite v3's error model;
# light wind. The LIDAR's sunlight fault and the gripper's faults are available
# (docs/faults.md): add e.g. {device: mav1/lidar, kind: lidar_sunlight, start_s: 0}
# to faults: or inject them live. The treasure-hunt judge scores the run
# (models/judges/treasure_hunt.yaml, docs/treasure-hunt-rig.md).
# The unmodified autonomy flies the mission (docs/treasure-hunt-mission.md) with the
# picking camera's stream and the payload node; start_autonomy: false leaves the MAV
# standing in the start zone with its devices open for an external onboard PC.
name: c3_treasure_hunt_1mav
description: Challenge 3 treasure hunt, one picking MAV, seeded arena, realistic sensors, base station, light wind
arena: mbzirc2017
treasure_hunt: c3_treasure_hunt
seed: 1
clock: lockstep
time_limit_s: {value: 1200, unit: s, min: 1, max: 1200, description: "the trial's 20 minutes (rules); the judge ends the run earlier when every disk is delivered"}
control_period_s: {value: 0.02, unit: s, min: 0.005, max: 0.1, description: lockstep period (the autonomy's 50 Hz control step)}
reply_timeout_s: {value: 1.0, unit: s, min: 0.01, max: 30, description: lockstep wait for each autonomy's reply per period (wall clock) before a missed deadline is counted}
sensors: realistic
basestation: true
radio:
  latency_s: {value: 0.05, unit: s, min: 0.0, max: 10.0, description: one-way radio latency (WiFi under load; as c1_landing_basestation)}
  loss_probability: {value: 0.0, unit: '1', min: 0.0, max: 1.0, description: datagram loss on every link (0 as c1_landing_basestation, whose mission events are sent once)}
landing_vehicle: {enabled: false}
wind:
  steady_world_m_s: [1.5, 0.8, 0.0]
  gust_std_m_s: 0.5
  gust_correlation_time_s: 3.0
vehicles:
  - id: mav1
    model: matrice100
    role: picking
    # In the start zone (10 m square centred at (-38, -23)).
    start_p_world_m: [-38.0, -23.0, 0.0]
    start_yaw_rad: 0.0
    flight_controller:
      app_id: 1022384
      app_key: 8bd0c6d1e4bde9be7d0bd3d85a3bbaf2b71ae27f71ea9f0c3a10a4ec7e8f6c35
      rc_mode: f
    mission: treasure_hunt
    start_autonomy: true
