# One picking MAV standing on the ground a metre from a treasure-hunt disk, for
# validating a payload-node driver (and the flight controller's) with `rig serve`:
# the gripper hangs under the body with its rod resting on the ground (rod switch
# closed), the LIDAR-Lite v3 looks down at the ground from its mount, and the
# payload node talks on a CAN-over-UDP bus whose address `rig serve` prints in the
# device map (`payload_bus`). Ideal sensors for the N1 (the LIDAR keeps its own
# error model). Challenge 3 has no picking mission in the autonomy yet.
name: c3_picking_bench
description: one picking MAV standing by the disks, payload node on CAN, devices exposed for external drivers
arena: mbzirc2017
disks: treasure_hunt_disks
seed: 1
clock: realtime
time_limit_s: {value: 3600, unit: s, min: 1, max: 86400, description: rig serve runs until SIGINT; rig run ends here}
landing_vehicle: {enabled: false}
vehicles:
  - id: mav1
    model: matrice100
    role: picking
    # 1 m from the disk yellow_1 at (-16, 0): the LIDAR (0.15 m ahead of the centre)
    # and the rod see the ground, not the disk.
    start_p_world_m: [-15.0, 0.0, 0.0]
    start_yaw_rad: 0.0
    flight_controller:
      app_id: 1022384
      app_key: 8bd0c6d1e4bde9be7d0bd3d85a3bbaf2b71ae27f71ea9f0c3a10a4ec7e8f6c35
      rc_mode: f
    mission: landing
    start_autonomy: false
