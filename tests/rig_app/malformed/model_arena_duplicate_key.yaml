# replaces: arenas/mbzirc2017.yaml
# expect: duplicate key 'arena'
# MBZIRC 2017 arena and the Challenge 1 landing vehicle (facts: shared/spec/mbzirc2017.md).
# Values marked (assumed) are not in the paper. Each parameter: value, unit, min, max, description.
arena:
  length_x_m: {value: 90.0, unit: m, min: 10.0, max: 500.0, description: arena extent along the field x axis (origin at the centre)}
  width_y_m: {value: 60.0, unit: m, min: 10.0, max: 500.0, description: arena extent along the field y axis}
  ground_friction_mu: {value: 0.6, unit: '1', min: 0.0, max: 2.0, description: Coulomb friction of the ground (sand, assumed)}
track:
  circle_radius_m: {value: 20.0, unit: m, min: 1.0, max: 100.0, description: radius of each circle of the figure eight}
  centre_distance_m: {value: 55.0, unit: m, min: 2.1, max: 300.0, description: distance between the two circle centres (must exceed twice the radius)}
  centre_world_m: {value: [0.0, 0.0], unit: m, description: crossing point of the figure eight in the field frame (x, y)}
  orientation_rad: {value: 0.0, unit: rad, min: -3.1416, max: 3.1416, description: direction of the line through both circle centres from the field x axis}
speed_schedule:
  start_times_s: {value: [0.0, 480.0], unit: s, description: times from the trial start at which each speed of speeds_m_s begins (15 km/h, slower after 8 minutes)}
  speeds_m_s: {value: [4.16667, 2.77778], unit: m/s, description: vehicle speed along the track for each interval (15 km/h then 10 km/h; assumed)}
  acceleration_limit_m_s2: {value: 0.5, unit: m/s^2, min: 0.01, max: 10.0, description: the vehicle ramps between scheduled speeds at this rate (assumed)}
platform:
  top_height_m: {value: 1.7, unit: m, min: 0.3, max: 5.0, description: height of the landing pattern above the ground (1.5 m in the draft rules)}
  length_m: {value: 1.5, unit: m, min: 0.5, max: 5.0, description: platform extent along the vehicle's heading (assumed)}
  width_m: {value: 1.5, unit: m, min: 0.5, max: 5.0, description: platform extent across the vehicle (assumed)}
  thickness_m: {value: 0.04, unit: m, min: 0.005, max: 0.5, description: platform plate thickness (assumed)}
  friction_mu: {value: 0.6, unit: '1', min: 0.0, max: 2.0, description: Coulomb friction of the painted steel plate against foam rubber (assumed)}
  ferromagnetic: {value: true, unit: bool, description: the plate attracts the MAV's foot magnets}
  pattern_outer_diameter_m: {value: 1.3, unit: m, min: 0.1, max: 5.0, description: outer diameter of the crossed circle (assumed)}
  pattern_line_width_m: {value: 0.05, unit: m, min: 0.005, max: 0.5, description: width of the circle and cross lines (assumed)}
chassis:
  length_m: {value: 3.0, unit: m, min: 0.5, max: 10.0, description: vehicle body below the platform, along the heading (assumed)}
  width_m: {value: 1.4, unit: m, min: 0.5, max: 5.0, description: vehicle body width (assumed)}
  height_m: {value: 1.2, unit: m, min: 0.1, max: 5.0, description: vehicle body height above the ground, below the platform plate (assumed)}
geodetic:
  origin_latitude_deg: {value: 24.4539, unit: deg, min: -90.0, max: 90.0, description: WGS84 latitude of the field centre (Abu Dhabi; assumed)}
  origin_longitude_deg: {value: 54.3773, unit: deg, min: -180.0, max: 180.0, description: WGS84 longitude of the field centre (assumed)}
  origin_height_m: {value: 5.0, unit: m, min: -500.0, max: 9000.0, description: ellipsoidal height of the ground at the field centre (assumed)}
  x_bearing_deg: {value: 90.0, unit: deg, min: -180.0, max: 360.0, description: compass bearing of the field x axis (90 makes the field frame east-north-up)}
  geoid_separation_m: {value: -33.0, unit: m, min: -120.0, max: 100.0, description: "ellipsoid minus mean sea level at the field, as a receiver reports it (EGM96 near Abu Dhabi, roughly; assumed)"}
basestation:
  antenna_p_world_m: {value: [-48.0, -33.0, 2.0], unit: m, description: "surveyed position of the base station's GNSS antenna in the field frame: just outside the arena's south-west corner, on a 2 m mast (assumed)"}
arena: {}
