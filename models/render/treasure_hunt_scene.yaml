# How the MBZIRC 2017 Challenge 3 (treasure hunt) objects look to the cameras
# (rig/render/treasure_hunt.hpp, load_treasure_hunt_look). Looks only: where the
# objects are is chosen by whoever builds a scene (the rig from its world, tests,
# bench_render, render_frame --scene treasure_hunt). The sand, the light and the
# arena's painted lines are models/render/arena_appearance.yaml.
# Facts (shared/spec/mbzirc2017.md): start zone 10 m x 10 m; drop box about 1 m x 1 m;
# disks 20 cm in diameter, red, green, blue, yellow, some on moving bases; orange
# 2 m x 0.2 m objects. Everything else is assumed. Albedos are linear RGB in [0, 1];
# the disk colours are those of models/arenas/treasure_hunt_disks.yaml.
# Each parameter: value, unit, min, max, description (linted by tests/params).
disks:
  diameter_m: {value: 0.2, unit: m, min: 0.01, max: 2.0, description: disk diameter (rules)}
  thickness_m: {value: 0.02, unit: m, min: 0.0, max: 0.5, description: the disk's top above what it lies on (models/arenas/treasure_hunt_disks.yaml)}
  red: {value: [0.80, 0.08, 0.06], unit: "1", description: albedo of a red disk (red, green, blue)}
  green: {value: [0.06, 0.55, 0.10], unit: "1", description: albedo of a green disk}
  blue: {value: [0.05, 0.12, 0.70], unit: "1", description: albedo of a blue disk}
  yellow: {value: [0.90, 0.78, 0.05], unit: "1", description: albedo of a yellow disk}
orange_object:
  length_m: {value: 2.0, unit: m, min: 0.01, max: 20.0, description: length of an orange object (rules)}
  width_m: {value: 0.2, unit: m, min: 0.01, max: 20.0, description: width of an orange object (rules)}
  thickness_m: {value: 0.04, unit: m, min: 0.0, max: 1.0, description: its top above the ground (assumed)}
  albedo: {value: [0.95, 0.45, 0.05], unit: "1", description: orange paint}
drop_box:
  size_x_m: {value: 1.0, unit: m, min: 0.05, max: 20.0, description: outer size along the box's heading (about 1 m; the size differed from the draft rules)}
  size_y_m: {value: 1.0, unit: m, min: 0.05, max: 20.0, description: outer size across its heading}
  wall_height_m: {value: 0.3, unit: m, min: 0.01, max: 5.0, description: height of the box's walls (assumed)}
  wall_albedo: {value: [0.6, 0.6, 0.65], unit: "1", description: colour of the walls (a scenario's choice; assumed light grey)}
  floor_albedo: {value: [0.36, 0.36, 0.39], unit: "1", description: colour of the box's floor (optional; without it the walls' colour times 0.6)}
moving_base:
  size_m: {value: 0.6, unit: m, min: 0.05, max: 10.0, description: side of the square platform a moving disk lies on (assumed)}
  height_m: {value: 0.2, unit: m, min: 0.0, max: 5.0, description: the platform's top above the ground (assumed)}
  albedo: {value: [0.12, 0.12, 0.12], unit: "1", description: dark grey platform (assumed)}
start_zone:
  size_m: {value: 10.0, unit: m, min: 0.5, max: 100.0, description: side of the square start zone (rules), to the outline's outer edge}
  line_width_m: {value: 0.1, unit: m, min: 0.005, max: 2.0, description: width of its painted outline (assumed, as the arena's lines)}
  colour: {value: [0.95, 0.95, 0.95], unit: "1", description: white paint (assumed)}
mav:
  diameter_m: {value: 0.65, unit: m, min: 0.05, max: 5.0, description: another MAV seen from above or below and its shadow, as a disk (Matrice 100 frame, 650 mm between diagonal motors)}
  albedo: {value: [0.1, 0.1, 0.1], unit: "1", description: dark grey frame}
gripper:
  albedo: {value: [0.12, 0.12, 0.13], unit: "1", description: the magnet and the rod under the camera (their geometry is models/devices/gripper.yaml)}
