# MBZIRC 2017 landing platform on the Challenge 1 vehicle: a crossed black
# circle on white (spec/mbzirc2017.md). The paper puts the pattern at about
# 1.7 m (1.5 m in the draft rules); the platform size and the circle and line
# dimensions are assumed. Platform frame: x along the vehicle's heading, y left,
# origin at the platform's centre; the cross's arms lie along x and y.
platform:
  size_x_m: {value: 1.5, unit: m, min: 0.1, max: 10.0, description: platform length along the vehicle (assumed)}
  size_y_m: {value: 1.5, unit: m, min: 0.1, max: 10.0, description: platform width (assumed)}
  height_m: {value: 1.7, unit: m, min: 0.0, max: 10.0, description: platform top above ground (paper; draft rules 1.5 m)}
pattern:
  outer_diameter_m: {value: 1.3, unit: m, min: 0.01, max: 10.0, description: outer diameter of the black circle (assumed)}
  line_width_m: {value: 0.05, unit: m, min: 0.001, max: 1.0, description: width of the circle's ring and of the cross's bars (assumed)}
  white: {value: [0.9, 0.9, 0.9], unit: "1", description: albedo of the white ground (red, green, blue)}
  black: {value: [0.05, 0.05, 0.05], unit: "1", description: albedo of the black circle and cross}
vehicle:
  length_m: {value: 4.0, unit: m, min: 0.1, max: 20.0, description: vehicle body below the platform, drawn as a box (assumed)}
  width_m: {value: 1.8, unit: m, min: 0.1, max: 10.0, description: vehicle body width (assumed)}
  colour: {value: [0.3, 0.3, 0.32], unit: "1", description: albedo of the vehicle body}
