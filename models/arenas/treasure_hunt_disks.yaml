# MBZIRC 2017 Challenge 3 (treasure hunt) disks (rig/world/disks.hpp). Facts:
# shared/spec/mbzirc2017.md: disks 20 cm in diameter, at most 0.5 kg, red, green,
# blue, yellow; the paper's simulation used 13 static objects. Thickness, friction,
# drag and the positions below are assumptions. A disk is a thin ferromagnetic
# cylinder (a steel plate on top, so the gripper's electromagnet holds it).
# Each parameter: value, unit, min, max, description (linted by tests/params).
disk:
  mass_kg: {value: 0.5, unit: kg, min: 0.01, max: 2.0, description: mass of one disk (the rules' upper bound)}
  diameter_m: {value: 0.2, unit: m, min: 0.05, max: 1.0, description: disk diameter}
  thickness_m: {value: 0.02, unit: m, min: 0.002, max: 0.2, description: disk height (assumed)}
  friction_mu: {value: 0.5, unit: '1', min: 0.0, max: 2.0, description: Coulomb friction of the disk surface (painted steel and plastic; assumed)}
  ferromagnetic: {value: true, unit: bool, description: the top plate attracts the gripper's electromagnet}
  drag_area_m2: {value: [0.004, 0.004, 0.03], unit: m^2, description: drag coefficient times area along the disk's x, y and axis (flat plate broadside Cd about 1.1 on 0.0314 m^2, edge-on 0.02 m x 0.2 m; assumed)}
# One entry per disk: unique name, colour class, nominal linear RGB (0..1) for the
# renderer, p_world_m = centre of its bottom face in the field frame (z = 0: on the
# ground), optional yaw_rad. Positions are an assumed arena layout.
placements:
  - {name: red_1, colour: red, rgb: [0.80, 0.08, 0.06], p_world_m: [-30.0, 12.0, 0.0]}
  - {name: red_2, colour: red, rgb: [0.80, 0.08, 0.06], p_world_m: [-12.0, -18.0, 0.0]}
  - {name: red_3, colour: red, rgb: [0.80, 0.08, 0.06], p_world_m: [8.0, 21.0, 0.0]}
  - {name: red_4, colour: red, rgb: [0.80, 0.08, 0.06], p_world_m: [33.0, -6.0, 0.0]}
  - {name: green_1, colour: green, rgb: [0.06, 0.55, 0.10], p_world_m: [-38.0, -20.0, 0.0]}
  - {name: green_2, colour: green, rgb: [0.06, 0.55, 0.10], p_world_m: [-5.0, 9.0, 0.0]}
  - {name: green_3, colour: green, rgb: [0.06, 0.55, 0.10], p_world_m: [18.0, -22.0, 0.0]}
  - {name: green_4, colour: green, rgb: [0.06, 0.55, 0.10], p_world_m: [38.0, 18.0, 0.0]}
  - {name: blue_1, colour: blue, rgb: [0.05, 0.12, 0.70], p_world_m: [-22.0, 24.0, 0.0]}
  - {name: blue_2, colour: blue, rgb: [0.05, 0.12, 0.70], p_world_m: [2.0, -8.0, 0.0]}
  - {name: blue_3, colour: blue, rgb: [0.05, 0.12, 0.70], p_world_m: [26.0, 5.0, 0.0]}
  - {name: yellow_1, colour: yellow, rgb: [0.90, 0.78, 0.05], p_world_m: [-16.0, 0.0, 0.0]}
  - {name: yellow_2, colour: yellow, rgb: [0.90, 0.78, 0.05], p_world_m: [14.0, 12.0, 0.0]}
