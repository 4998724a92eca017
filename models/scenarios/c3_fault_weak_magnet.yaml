# The gripper's electromagnet weakened (force_scale) from the first climb above 5.5 m (the
# carry to the drop zone at 8 m) for 10 s: the disk may fall on the way. The mission must
# notice (the attached-object check), go back, find the disk and pick it again once the
# magnet is back (docs/treasure-hunt-mission.md). The scale: the gripper holds with
# 100 N (models/devices/gripper.yaml, assumed), so 0.3 (30 N) still holds the 0.5 kg disk
# (4.9 N) six times over through every manoeuvre; 0.05 (5 N, about its weight) lets it
# go under the carry's first acceleration.
# Otherwise c3_treasure_hunt_1mav (seed 1); tests/rig_app/treasure_hunt_faults_test.cpp
# checks it.
name: c3_fault_weak_magnet
description: Challenge 3 with the gripper's magnet weakened during the first carry
arena: mbzirc2017
treasure_hunt: c3_treasure_hunt
seed: 1
clock: lockstep
time_limit_s: {value: 240, unit: s, min: 1, max: 1200, description: "long enough for the fault, the mission's answer and a delivery (seed 1)"}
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
faults:
  - {device: mav1/gripper, kind: weak_magnet, when: {height_above_m: 5.5}, duration_s: 10, force_scale: 0.05}
