# Payload of a picking (treasure hunt) Matrice 100: where the LIDAR-Lite v3 and the
# gripper sit on the body (rig/payload). Body frame FLU, origin at the centre of mass
# (docs/world.md). The paper (Fig. 2, right) shows the LIDAR and the gripper under the
# centre frame but gives no dimensions: the positions are assumptions.
# Each parameter: value, unit, min, max, description (linted by tests/params).
lidar:
  p_body_m: {value: [0.15, 0.0, -0.07], unit: m, description: beam origin of the LIDAR-Lite v3 in the body frame (under the front of the centre frame, clear of the gripper and a held 20 cm disk; assumed)}
  direction_body: {value: [0.0, 0.0, -1.0], unit: '1', description: beam direction in the body frame (straight down; normalised on load)}
  sample_rate_hz: {value: 50.0, unit: Hz, min: 0.1, max: 500.0, description: measurements per second (datasheet default repetition about 50 Hz, 500 Hz maximum)}
gripper:
  pivot_p_body_m: {value: [0.0, 0.0, -0.08], unit: m, description: centre of the gripper's ball joint in the body frame (just under the centre frame; assumed)}
