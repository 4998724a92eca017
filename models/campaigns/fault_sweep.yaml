# Every fault kind of the fault schedule (docs/faults.md) at least once on the
# Challenge 1 landing, at half camera resolution, with what the aircraft should
# still do: land within 0.35 m of the platform centre for the faults the team
# met and flew through, survive (no crash, never above the 20 m ceiling) for
# those that take the computer's control away. A failing expectation is a
# finding, not something to relax here. Run with
#   rig campaign run models/campaigns/fault_sweep.yaml --out runs/fault_sweep
# (docs/campaigns.md; about 40 landing runs, roughly a minute each in lockstep).
# Times: take-off at 0 s, search at 8 m from about 12 s, first detection near
# 30 s, touchdown near 37 s (c1_landing seed 1 at half resolution).
name: fault_sweep
description: every fault kind on c1_landing at camera scale 0.5, with the expected outcome
seed: 2017
ceiling_m: 20
slurm: {cpus_per_task: 2, mem_mb: 2048, time_limit_min: 20, array_throttle: 16}
defaults:
  scenario: c1_landing
  seeds: [1, 2]
  camera_scale: 0.5
  clock: lockstep
  samples: 2
  # The GNSS and barometer kinds act on the sensor error models behind the N1's
  # estimate; a shorter lockstep wait keeps runs with a lossy FC line quick
  # (as in c1_landing_faults).
  overrides: {sensors: realistic, reply_timeout_s: 0.25}
  expect: landed
  limits: {touchdown_offset_m: {max: 0.35}}

entries:
  - name: nominal
    description: no fault, the baseline of the pass rates
    overrides: {sensors: realistic}

  - name: flown_through
    description: faults the paper's team met and the landing must ride out
    fault_sets:
      - name: gnss_drift_scale
        faults:
          - {device: world/gnss_atmosphere, kind: gnss_drift_scale, at_s: 0, scale: {uniform: [0, 3]}}
      - name: gnss_jump
        faults:
          - {device: mav1/gnss, kind: gnss_jump, when: {height_above_m: 6}, duration_s: 10, offset_ned_m: [3, -2, 0]}
      - name: gnss_outage
        faults:
          - {device: mav1/gnss, kind: gnss_outage, at_s: 15, duration_s: 3}
      - name: baro_drift_ramp
        faults:
          - {device: mav1/baro, kind: baro_drift_ramp, at_s: 5, duration_s: 40, rate_m_s: {uniform: [0.01, 0.03]}}
      - name: foot_switch_stuck
        faults:
          - {device: mav1/feet, kind: foot_switch_stuck, when: {height_above_m: 3}, switches: [5], state: closed}
      - name: weak_magnet
        faults:
          - {device: mav1/feet, kind: weak_magnet, at_s: 0, force_scale: 0.5}
      - name: serial_byte_loss
        faults:
          - {device: mav1/fc, kind: serial_byte_loss, at_s: 20, duration_s: 5, probability: 0.001, direction: to_driver}
      - name: serial_corruption
        faults:
          - {device: mav1/fc, kind: serial_corruption, at_s: 20, duration_s: 5, probability: 0.0005, direction: to_driver}
      - name: serial_latency
        faults:
          - {device: mav1/fc, kind: serial_latency, at_s: 25, duration_s: 5, latency_s: 0.03}
      - name: serial_disconnect_feet
        faults:
          - {device: mav1/feet, kind: serial_disconnect, at_s: 15, duration_s: 2}
      - name: camera_disconnect
        faults:
          - {device: mav1/cameras, kind: camera_disconnect, when: {height_below_m: 6}, duration_s: 3, camera: bottom}
      - name: wind_gust
        faults:
          - {device: world/wind, kind: wind_gust, at_s: 30, duration_s: 8, gust_world_m_s: [0, {uniform: [3, 6]}, 0], rise_time_s: 2}
      - name: motor_weak
        faults:
          - {device: mav1/motors, kind: motor_failure, at_s: 20, rotor: 2, thrust_scale: 0.9}
      - name: radio_loss
        faults:
          - {device: world/radio, kind: radio_loss, at_s: 0, probability: 0.3}
      - name: radio_latency
        faults:
          - {device: world/radio, kind: radio_latency, at_s: 0, latency_s: 0.2}
      - name: radio_partition
        faults:
          - {device: mav1/radio, kind: radio_partition, at_s: 10, duration_s: 10}
      # A landing MAV has no LIDAR, gripper or payload node in rig run: these are
      # reported at the start as not emulated and ignored; the landing must not notice.
      - name: payload_kinds_unbound
        faults:
          - {device: mav1/lidar, kind: lidar_sunlight, at_s: 5}
          - {device: mav1/lidar, kind: lidar_no_return, at_s: 10, duration_s: 5}
          - {device: mav1/gripper, kind: rod_switch_stuck, at_s: 5, state: closed}
          - {device: mav1/payload, kind: can_bus_off, at_s: 5, duration_s: 5}

  - name: control_taken_away
    description: faults that take control from the computer; a landing is not required, a crash is a finding
    expect: survived
    limits: {}
    fault_sets:
      - name: compass_failsafe
        faults:
          - {device: mav1/fc, kind: compass_failsafe, at_s: 20, duration_s: 5, field_gauss: 0.5}
      - name: serial_disconnect_fc
        faults:
          - {device: mav1/fc, kind: serial_disconnect, at_s: 20, duration_s: 2}
      - name: motor_degraded
        faults:
          - {device: mav1/motors, kind: motor_failure, at_s: 20, rotor: 0, thrust_scale: 0.7}

  - name: basestation_radio
    description: the base station's corrections lost or cut off; the MAV flies on raw GNSS
    scenario: c1_landing_basestation
    overrides: {}
    fault_sets:
      - name: corrections_lost
        faults:
          - {device: world/basestation_radio, kind: radio_loss, at_s: 0, probability: 0.5}
      - name: corrections_partitioned
        faults:
          - {device: world/basestation_radio, kind: radio_partition, at_s: 10, duration_s: 15}
