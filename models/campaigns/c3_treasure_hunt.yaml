# Issue 18's table: the one-MAV treasure hunt in the six seeded arenas (seeds 1-6 pick
# layouts 1-6 of models/arenas/c3_treasure_hunt.yaml), and the four faults it must
# survive, each flown by the unmodified autonomy in lockstep at half-resolution cameras.
#   rig campaign run models/campaigns/c3_treasure_hunt.yaml --out runs/c3_treasure_hunt --jobs 2
#   scripts/hunt_table runs/c3_treasure_hunt      # arena, objects, points, time, picks, wall time
# Each arena run is a 20-minute trial (less when every disk is delivered): about 20 minutes
# of wall time alone, 30 with two at once on two cores.
name: c3_treasure_hunt
description: the treasure hunt, one MAV, six arenas and four faults
seed: 18
defaults:
  camera_scale: 0.5
  clock: lockstep
entries:
  - name: six_arenas
    description: "every disk delivered within 18:00 of the 20 minutes (issue 18's goal; the paper: 21:12)"
    scenario: c3_treasure_hunt_1mav
    seeds: {from: 1, to: 6}
    expect: completed
    limits: {sim_time_s: {max: 1080}, max_height_m: {max: 9}}

  - name: faults
    description: "the four faults of issue 18, each survived (no crash, under the ceiling)"
    scenarios: [c3_fault_lidar_sunlight, c3_fault_rod_switch_stuck, c3_fault_weak_magnet,
                c3_fault_can_bus_off]
    seeds: [1]
    expect: survived
    limits: {max_height_m: {max: 9}}
