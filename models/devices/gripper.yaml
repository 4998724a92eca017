# The picking MAV's gripper (rig/payload/gripper.hpp). Facts: shared/spec/devices.md and
# the paper (Fig. 2 right, Table 1): an electromagnet on a telescopic rod on a damped ball
# joint; the rod extends by gravity to 31 cm and shortens to 19 cm on contact; a push
# button (rod switch) detects the shortening; 220 g in all. Everything else is assumed.
# Rod length = distance from the ball joint's centre to the magnet's face.
# Each parameter: value, unit, min, max, description (linted by tests/params).
rod:
  length_extended_m: {value: 0.31, unit: m, min: 0.05, max: 2.0, description: rod length when hanging free (extended by gravity; devices.md)}
  length_shortest_m: {value: 0.19, unit: m, min: 0.02, max: 2.0, description: rod length when pushed in to its stop (devices.md)}
  switch_shortening_m: {value: 0.01, unit: m, min: 0.0005, max: 0.1, description: the rod switch closes when the rod is shorter than length_extended_m by more than this (push button travel; assumed)}
  friction_n: {value: 0.2, unit: N, min: 0.0, max: 20.0, description: Coulomb friction of the telescopic slide (must stay below the moving part's weight so gravity extends it; assumed)}
  tube_length_m: {value: 0.14, unit: m, min: 0.01, max: 2.0, description: length of the outer tube below the ball joint, its collision cylinder (less than length_shortest_m minus the magnet thickness; assumed)}
  tube_radius_m: {value: 0.012, unit: m, min: 0.001, max: 0.2, description: radius of the outer tube's collision cylinder (assumed)}
ball_joint:
  damping_n_m_s_rad: {value: 0.02, unit: N*m*s/rad, min: 0.0, max: 10.0, description: viscous damping of the ball joint (torque per rad/s of swing rate relative to the MAV; assumed, swings settle in about a second)}
mass:
  total_kg: {value: 0.22, unit: kg, min: 0.01, max: 2.0, description: mass of the whole gripper (devices.md)}
  moving_kg: {value: 0.09, unit: kg, min: 0.001, max: 2.0, description: mass of the sliding part (inner rod and magnet); the rest is the tube on the ball joint (assumed)}
magnet:
  face_size_m: {value: 0.05, unit: m, min: 0.005, max: 0.5, description: side of the magnet's square face (collision box; assumed)}
  thickness_m: {value: 0.025, unit: m, min: 0.002, max: 0.2, description: height of the magnet body (collision box; assumed)}
  hold_force_n: {value: 100.0, unit: N, min: 0.0, max: 5000.0, description: pull at zero gap on the disk's steel plate, and the hold force that breaks a firm hold (12 V holding electromagnet of about 40 mm; assumed)}
  gap_scale_m: {value: 0.002, unit: m, min: 0.0001, max: 0.1, description: "gap at which the pull falls to a quarter: F = hold_force_n / (1 + gap/gap_scale_m)^2 (assumed)"}
  range_m: {value: 0.03, unit: m, min: 0.001, max: 0.5, description: beyond this gap the magnet exerts no force (where the law has fallen below 0.5 N)}
