# MBZIRC 2017 Challenge 3 (treasure hunt) arenas: the generator of
# rig/world/treasure_hunt_arena.hpp draws one layout per layout seed, like the
# paper's simulation (Sec. 8: six randomised arenas with 13 static objects and 3
# yellow dynamic ones). The field itself (90 m x 60 m, the geodetic origin) is
# models/arenas/mbzirc2017.yaml. Facts (shared/spec/mbzirc2017.md): start zone
# 10 m x 10 m; drop box about 1 m x 1 m; disks 20 cm, at most 0.5 kg, red, green,
# blue, yellow, some on moving bases at most 5 km/h (in fact much slower); orange
# 2 m x 0.2 m objects. Everything marked (assumed) is not in the rules or the
# paper. docs/treasure-hunt-rig.md. Each parameter: value, unit, min, max, description.
layout:
  layout_seeds: {value: [2017001, 2017002, 2017003, 2017004, 2017005, 2017006], unit: '1', description: "one seed per arena layout; scenario seed s selects layout ((s - 1) mod 6) + 1"}
  static_disks: {value: [4, 4, 3, 2], unit: count, description: "static disks per colour (red, green, blue, yellow): 13 as in the paper's simulation (split assumed)"}
  moving_disks: {value: 3, unit: count, min: 0, max: 10, description: yellow disks on moving bases (the paper's simulation)}
  orange_objects: {value: 2, unit: count, min: 0, max: 10, description: "large orange objects (2 kg, for two MAVs; no one picks them; assumed count)"}
  field_margin_m: {value: 3.0, unit: m, min: 0.5, max: 20.0, description: objects keep this distance from the arena's edge (assumed)}
  min_spacing_m: {value: 4.0, unit: m, min: 0.5, max: 20.0, description: least distance between two objects (assumed)}
  zone_clearance_m: {value: 3.0, unit: m, min: 0.0, max: 20.0, description: objects keep this distance outside the start and drop zones (assumed)}
start_zone:
  centre_world_m: {value: [-38.0, -23.0], unit: m, description: "centre of the 10 m start zone in the field frame: the arena's south-west corner (assumed)"}
  size_m: {value: 10.0, unit: m, min: 1.0, max: 50.0, description: side of the square start zone (rules)}
drop_zone:
  centre_world_m: {value: [0.0, -24.0], unit: m, description: "centre of the drop zone: the middle of the arena's south side, reachable from every sector (assumed)"}
  size_m: {value: 4.0, unit: m, min: 1.2, max: 30.0, description: side of the square drop zone the box stands in (assumed)}
  box_margin_m: {value: 0.5, unit: m, min: 0.0, max: 10.0, description: the box's centre keeps this plus half its diagonal inside the zone's edge (assumed)}
drop_box:
  size_x_m: {value: 1.0, unit: m, min: 0.2, max: 5.0, description: outer size along the box's heading (about 1 m)}
  size_y_m: {value: 1.0, unit: m, min: 0.2, max: 5.0, description: outer size across its heading}
  wall_height_m: {value: 0.3, unit: m, min: 0.05, max: 2.0, description: height of its walls (assumed; the render look's)}
  wall_thickness_m: {value: 0.02, unit: m, min: 0.005, max: 0.2, description: thickness of its walls (assumed)}
  friction_mu: {value: 0.5, unit: '1', min: 0.0, max: 2.0, description: friction of its walls (plywood; assumed)}
moving_base:
  size_m: {value: 0.6, unit: m, min: 0.25, max: 5.0, description: side of the square platform (models/render/treasure_hunt_scene.yaml; assumed)}
  height_m: {value: 0.2, unit: m, min: 0.05, max: 2.0, description: its top above the ground (assumed)}
  speed_m_s: {value: 0.5, unit: m/s, min: 0.0, max: 1.3889, description: "speed along its circle (the rules: at most 5 km/h = 1.39 m/s; the paper: in fact much slower; assumed)"}
  circle_radius_m: {value: 4.0, unit: m, min: 0.5, max: 20.0, description: radius of its circular path (assumed)}
  friction_mu: {value: 0.8, unit: '1', min: 0.1, max: 2.0, description: friction of its top (a rubber mat; assumed)}
orange_object:
  size_m: {value: [2.0, 0.2, 0.04], unit: m, description: "length, width and height of an orange object (rules; height assumed)"}
markings:
  count: {value: 12, unit: count, min: 0, max: 200, description: "painted coloured patches on the sand (the arena's colour markings; count assumed)"}
  length_m: {value: [1.0, 4.0], unit: m, description: range of a patch's length (assumed)}
  width_m: {value: [0.1, 0.4], unit: m, description: range of a patch's width (assumed)}
  rgb: {value: [0.75, 0.12, 0.08, 0.85, 0.72, 0.08, 0.10, 0.20, 0.65, 0.95, 0.95, 0.95], unit: '1', description: "paint colours to draw from as RGB triples (red, yellow, blue, white: close to the disks' colours on purpose; assumed)"}
colours:
  red: {value: [0.80, 0.08, 0.06], unit: '1', description: nominal linear RGB of a red disk (models/render/treasure_hunt_scene.yaml)}
  green: {value: [0.06, 0.55, 0.10], unit: '1', description: a green disk}
  blue: {value: [0.05, 0.12, 0.70], unit: '1', description: a blue disk}
  yellow: {value: [0.90, 0.78, 0.05], unit: '1', description: a yellow disk}
disk:
  mass_kg: {value: 0.5, unit: kg, min: 0.01, max: 2.0, description: mass of one disk (the rules' upper bound)}
  diameter_m: {value: 0.2, unit: m, min: 0.05, max: 1.0, description: disk diameter}
  thickness_m: {value: 0.02, unit: m, min: 0.002, max: 0.2, description: disk height (assumed)}
  friction_mu: {value: 0.5, unit: '1', min: 0.0, max: 2.0, description: Coulomb friction of the disk surface (assumed)}
  ferromagnetic: {value: true, unit: bool, description: the top plate attracts the gripper's electromagnet}
  drag_area_m2: {value: [0.004, 0.004, 0.03], unit: m^2, description: "drag coefficient times area along the disk's x, y and axis (as models/arenas/treasure_hunt_disks.yaml)"}
