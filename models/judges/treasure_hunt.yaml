# How rig run scores MBZIRC 2017 Challenge 3, the treasure hunt (rig/app/treasure_hunt_judge.hpp).
# The arena (disks, drop zone, drop box) is models/arenas/c3_treasure_hunt.yaml.
# The points per colour are an ASSUMPTION: neither the paper nor shared/spec/mbzirc2017.md
# gives the 2017 rules' table (the paper reports only normalised totals, e.g. 53.846 for
# our team); docs/treasure-hunt-rig.md states it. Half points for a disk in the drop zone
# but not in the box are the rules' (spec). Each parameter: value, unit, min, max, description.
crash_tilt_deg: {value: 70.0, unit: deg, min: 10, max: 180, description: "a MAV tilted beyond this once airborne has crashed"}
points:
  red: {value: 1.0, unit: points, min: 0, max: 100, description: "a static red disk in the drop box (assumed)"}
  green: {value: 1.0, unit: points, min: 0, max: 100, description: "a static green disk in the drop box (assumed)"}
  blue: {value: 2.0, unit: points, min: 0, max: 100, description: "a static blue disk in the drop box (assumed)"}
  yellow: {value: 2.0, unit: points, min: 0, max: 100, description: "a static yellow disk in the drop box (assumed)"}
  moving: {value: 3.0, unit: points, min: 0, max: 100, description: "a disk picked from a moving base, in the drop box (assumed: moving objects scored more)"}
  zone_fraction: {value: 0.5, unit: '1', min: 0, max: 1, description: "a disk in the drop zone but not in the box earns this fraction of its points (rules: half)"}
trial_time_s: {value: 1200.0, unit: s, min: 60, max: 7200, description: "the trial's time (rules: 20 minutes); the run ends at the scenario's limit or this, whichever is first"}
ceiling_m: {value: 20.0, unit: m, min: 1, max: 200, description: "the hard safety ceiling above the ground (rules); each climb of the body above it is a violation"}
rest_speed_m_s: {value: 0.05, unit: m/s, min: 0.001, max: 1, description: "a disk whose mean speed over rest_time_s is below this is at rest (it stayed within 2.5 cm: jitter on the box floor is rest, a disk on a moving base never is)"}
rest_time_s: {value: 0.5, unit: s, min: 0, max: 10, description: "a disk is judged where it has been at rest this long (after a drop it bounces)"}
pick_attempt_height_m: {value: 1.0, unit: m, min: 0.2, max: 10, description: "the body below this height with the magnet on starts a pick attempt (the gripper reaches 0.47 m below the body)"}
pick_attempt_end_height_m: {value: 2.0, unit: m, min: 0.3, max: 20, description: "the attempt ends when the body climbs above this or the magnet goes off; holding nothing then, it failed"}
