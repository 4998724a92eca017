# One MAV on the ground with ideal sensors (no noise, no drift: the fused
# height reads exactly 0 on the ground and holds steady in a hover, as DJI's
# own simulator reports it), for validating a flight-controller driver with
# `rig serve`: the rig prints the device map and waits for the driver.
name: fc_validation
description: one MAV on the ground, ideal sensors, devices exposed for an external driver
arena: mbzirc2017
seed: 1
clock: realtime
time_limit_s: {value: 3600, unit: s, min: 1, max: 86400, description: rig serve runs until SIGINT; rig run ends here}
landing_vehicle: {enabled: false}
vehicles:
  - id: mav1
    model: matrice100
    role: landing
    start_p_world_m: [0.0, 0.0, 0.0]
    start_yaw_rad: 0.0
    flight_controller:
      app_id: 1022384
      app_key: 8bd0c6d1e4bde9be7d0bd3d85a3bbaf2b71ae27f71ea9f0c3a10a4ec7e8f6c35
      rc_mode: f
    mission: landing
    start_autonomy: false
