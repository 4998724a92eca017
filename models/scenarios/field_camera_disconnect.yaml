# Both cameras off the USB bus for 3 s during the approach (the paper's USB 3.0
# camera connection, Sec. 8 and 9: on the landing MAV both cameras shared one bus,
# and connectivity errors took a camera off it until it was plugged in again):
# each camera's stream hangs up and no frames come. The tracker loses the pattern,
# the mission gives up the approach and flies back to the search point; the
# streams come back by themselves (re-enumerated, sequence from 0), the pattern
# is found again and the MAV lands. docs/field-record.md.
name: field_camera_disconnect
description: Challenge 1 with both cameras off the USB bus for 3 s during the approach
arena: mbzirc2017
seed: 1
clock: lockstep
time_limit_s: {value: 90, unit: s, min: 1, max: 1200, description: the run ends as a timeout after this much simulated time}
control_period_s: {value: 0.02, unit: s, min: 0.005, max: 0.1, description: lockstep period (the autonomy's 50 Hz control step)}
late_threshold_s: {value: 0.025, unit: s, min: 0.0, max: 10, description: "realtime and scaled clocks: a rig further behind the wall clock than this skips camera exposures instead of slowing the world down (about one 40 Hz frame)"}
reply_timeout_s: {value: 1.0, unit: s, min: 0.01, max: 30, description: lockstep wait for each autonomy's reply per period (wall clock) before a missed deadline is counted}
sensors: realistic
expected_outcome: landed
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
  # On the way down from the 8 m search height: the approach's glide path. Both
  # cameras on the one bus drop together.
  - {device: mav1/cameras, kind: camera_disconnect, camera: bottom, when: {height_below_m: 6}, duration_s: 3}
  - {device: mav1/cameras, kind: camera_disconnect, camera: front, when: {height_below_m: 6}, duration_s: 3}
