# The goal of issue 20: 200 half-resolution Challenge 1 landings with faults
# through the local backend on one 2-core machine. Half are c1_landing_faults
# as written (six scheduled faults) over 100 seeds; half are c1_landing with a
# mixed fault set whose parameters are drawn from ranges (50 draws x 2 seeds).
#   rig campaign run models/campaigns/c1_landing_200.yaml --out runs/c1_landing_200
# About a minute per run in lockstep; with --jobs 2 on two cores roughly 1.5 to 2 h.
name: c1_landing_200
description: 200 half-resolution c1_landing runs with faults (scheduled and sampled)
seed: 20
defaults:
  camera_scale: 0.5
  clock: lockstep
  expect: landed
  limits: {touchdown_offset_m: {max: 0.35}}
entries:
  - name: scheduled
    description: c1_landing_faults (baro drift, GNSS jump, FC byte loss and latency, stuck foot switch, gust)
    scenario: c1_landing_faults
    seeds: {from: 1, to: 100}

  - name: sampled
    description: c1_landing with the same kinds at parameters drawn from ranges
    scenario: c1_landing
    overrides: {sensors: realistic, reply_timeout_s: 0.25}
    seeds: [1, 2]
    samples: 50
    fault_sets:
      - name: mixed
        faults:
          - {device: mav1/baro, kind: baro_drift_ramp, at_s: {uniform: [2, 15]}, duration_s: 40, rate_m_s: {uniform: [-0.03, 0.03]}}
          - {device: mav1/gnss, kind: gnss_jump, when: {height_above_m: {uniform: [3, 7]}}, duration_s: {uniform: [2, 10]}, offset_ned_m: [{uniform: [-3, 3]}, {uniform: [-3, 3]}, 0]}
          - {device: mav1/fc, kind: serial_byte_loss, at_s: {uniform: [10, 30]}, duration_s: 5, probability: {uniform: [0, 0.002]}, direction: {choice: [to_driver, from_driver, both]}}
          - {device: mav1/fc, kind: serial_latency, at_s: {uniform: [10, 35]}, duration_s: 5, latency_s: {uniform: [0, 0.04]}}
          - {device: world/wind, kind: wind_gust, at_s: {uniform: [15, 35]}, duration_s: 8, gust_world_m_s: [{uniform: [-4, 4]}, {uniform: [-4, 4]}, 0], rise_time_s: {uniform: [1, 3]}}
